// io/ply_reader.h: PLY files load (ASCII with extra properties and a quad, CRLF line ends,
// binary little- and big-endian with doubles and lists, gzip-compressed), and random corruptions
// are input errors, never crashes. Files refused by rule: test_bad_scene_files.cpp.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "core/error.h"
#include "io/ply_reader.h"
#include "io/scene_loader.h"
#include "tests/support/mesh_files.h"
#include "tests/support/temp_files.h"

namespace lsb {
namespace {

using namespace lsb::testing;

TEST(PlyReader, AsciiWithExtraPropertiesAndAQuad) {
    TempDir dir("lsb_test_io");
    const Scene scene = load_scene(write_file(dir.file("tiny.ply"), kRichAsciiPly));
    expect_quad_and_triangle(scene);
    EXPECT_EQ(scene.name, "tiny");
    EXPECT_EQ(scene.views.size(), 3u);  // not in the manifest: default views and lights
    EXPECT_EQ(scene.lights.size(), 3u);
}

TEST(PlyReader, AsciiWithCrLfLineEnds) {
    TempDir dir("lsb_test_io");
    std::string crlf;
    for (const char* p = kRichAsciiPly; *p; ++p) {
        if (*p == '\n') crlf += '\r';
        crlf += *p;
    }
    expect_quad_and_triangle(load_scene(write_file(dir.file("crlf.ply"), crlf)));
}

TEST(PlyReader, BinaryLittleEndianWithDoublesListsAndVertexIndex) {
    TempDir dir("lsb_test_io");
    expect_quad_and_triangle(load_scene(write_file(dir.file("le.ply"), rich_binary_ply(false))));
}

TEST(PlyReader, BinaryBigEndian) {
    TempDir dir("lsb_test_io");
    expect_quad_and_triangle(load_scene(write_file(dir.file("be.ply"), rich_binary_ply(true))));
}

TEST(PlyReader, GzipCompressedThroughZlib) {
    TempDir dir("lsb_test_io");
    const Scene ascii = load_scene(write_file(dir.file("tiny.ply.gz"), gzipped(kRichAsciiPly)));
    expect_quad_and_triangle(ascii);
    EXPECT_EQ(ascii.name, "tiny");
    expect_quad_and_triangle(load_scene(write_file(dir.file("bin.PLY.GZ"), gzipped(rich_binary_ply(false)))));
}

/// Loading must succeed or throw InputError; anything else (a crash, another exception) fails.
void expect_loads_or_input_error(const std::string& path) {
    try {
        load_scene(path);
    } catch (const InputError&) {
    } catch (const std::exception& e) {
        ADD_FAILURE() << path << ": not an InputError: " << e.what();
    }
}

TEST(PlyReader, RandomCorruptionsAreInputErrorsNeverCrashes) {
    TempDir dir("lsb_test_io");
    std::mt19937 rng(17);
    const std::string originals[] = {kRichAsciiPly, rich_binary_ply(false)};
    for (int trial = 0; trial < 400; ++trial) {
        std::string bytes = originals[trial % 2];
        switch (rng() % 3) {
            case 0: bytes.resize(rng() % bytes.size()); break;                          // truncate
            case 1: for (int k = 0; k < 3; ++k) bytes[rng() % bytes.size()] = char(rng()); break;  // overwrite
            default: bytes.insert(rng() % bytes.size(), 1, char("0123456789 -\n"[rng() % 13])); break;
        }
        expect_loads_or_input_error(write_file(dir.file("mutant.ply"), bytes));
    }
}

}  // namespace
}  // namespace lsb
