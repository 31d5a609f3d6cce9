// Strict numbers in scene files: every OBJ `v` coordinate and `f` index, and every ASCII PLY
// coordinate and face index, is a number or the file is refused (exit 2) naming the file, the
// line and the token. tinyobjloader alone reads `nan`, `inf` and words as 0 and wraps indices
// beyond 32 bits into range, so such a file used to load silently as another scene.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.h"
#include "io/obj_reader.h"
#include "io/ply_reader.h"
#include "tests/support/lsbench_process.h"

using namespace lsb;
namespace fs = std::filesystem;

namespace {

const std::string kTriangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";

/// read_obj refuses `file` with a message naming the file, `line` and `token`.
void expect_obj_refused(const std::string& file, int line, const std::string& token) {
    SCOPED_TRACE(file);
    try {
        read_obj(file, "bad.obj");
        ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
        const std::string m = e.what();
        EXPECT_EQ(m.rfind("bad.obj: ", 0), 0u) << m;
        EXPECT_NE(m.find("line " + std::to_string(line) + ":"), std::string::npos) << m;
        EXPECT_NE(m.find("'" + token + "'"), std::string::npos) << m;
    }
}

TEST(StrictObj, CoordinatesThatAreNotNumbersAreRefused) {
    for (const char* token : {"nan", "NaN", "inf", "-inf", "infinity", "abc", "1.5e", "1e+", "0x10", "1,5", "--1", "1.0f",
                              "+", ".", "e5"}) {
        expect_obj_refused(kTriangle + "v 0 " + token + " 0\nf 1 2 3\n", 4, token);
    }
    // Finite as a double, beyond float's range.
    expect_obj_refused(kTriangle + "v 1e39 0 0\nf 1 2 3\n", 4, "1e39");
    expect_obj_refused(kTriangle + "v -3.5e38 0 0\nf 1 2 3\n", 4, "-3.5e38");
    // A coordinate missing.
    expect_obj_refused(kTriangle + "v 1 2\nf 1 2 3\n", 4, "v 1 2");
}

TEST(StrictObj, FaceIndicesThatAreNotIndicesAreRefused) {
    expect_obj_refused(kTriangle + "f 1 2 4294967297\n", 4, "4294967297");  // wrapped to 1 before
    expect_obj_refused(kTriangle + "f 1 2 -4294967295\n", 4, "-4294967295");
    expect_obj_refused(kTriangle + "f 1 2 2147483648\n", 4, "2147483648");
    expect_obj_refused(kTriangle + "f 1 2 abc\n", 4, "abc");
    expect_obj_refused(kTriangle + "f 1 2 3.0\n", 4, "3.0");
    expect_obj_refused(kTriangle + "f 1 2 0\n", 4, "0");
    expect_obj_refused(kTriangle + "f 1/1 2/x 3/3\n", 4, "2/x");
    expect_obj_refused(kTriangle + "f 1 2 3/1/1/1\n", 4, "3/1/1/1");
    expect_obj_refused(kTriangle + "f /1 2 3\n", 4, "/1");
    // Fewer than three corners.
    expect_obj_refused(kTriangle + "f 1 2\n", 4, "f 1 2");
    expect_obj_refused(kTriangle + "f\n", 4, "f");
}

TEST(StrictObj, TheLineCountsEveryKindOfLineEnd) {
    expect_obj_refused("# comment\r\nv 0 0 0\r\nv 1 0 0\rv 0 nan 0\nf 1 2 3\n", 4, "nan");
}

TEST(StrictObj, EveryValidFormStillLoads) {
    const IndexedMesh mesh = read_obj(
        "v -0 +1. .5\n"
        "v 1e0 0 0   # a comment\n"
        "\tv 0 1E-2 0 1.0\n"                     // w
        "v 0 0 1 0.5 0.5 0.5\r\n"               // vertex colours
        "v 0 0 2e-999\n"                         // underflows to 0, as tinyobjloader reads it
        "vt 0.5 nan\n"                            // not a position: lsbench ignores it
        "f 1 2 3\n"
        "f 1/1 2/1 3/1\n"
        "f 1//1 2//1 4//1\n"
        "f -1 -2 -3 +1\n",
        "good.obj");
    EXPECT_EQ(mesh.vertices.size(), 5u);
    EXPECT_EQ(mesh.triangle_count(), 5u);
    EXPECT_EQ(mesh.vertices[0], Vec3(0, 1, 0.5f));
    EXPECT_EQ(mesh.vertices[4], Vec3(0, 0, 0));
}

/// read_ply refuses `file` with a message naming the file, `line` and `token`.
void expect_ply_refused(const std::string& body, int line, const std::string& token) {
    const std::string file =
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty double z\n"
        "element face 1\nproperty list uchar int vertex_indices\nend_header\n" + body;
    SCOPED_TRACE(body);
    try {
        read_ply(file, "bad.ply");
        ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
        const std::string m = e.what();
        EXPECT_EQ(m.rfind("bad.ply: ", 0), 0u) << m;
        EXPECT_NE(m.find("line " + std::to_string(line)), std::string::npos) << m;
        EXPECT_NE(m.find(token), std::string::npos) << m;
    }
}

TEST(StrictPly, AsciiCoordinatesAndIndicesAreNumbers) {
    // The header is 9 lines: the body starts at line 10.
    expect_ply_refused("0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n", 11, "'nan'");
    expect_ply_refused("0 0 0\n1 0 0\n0 1 inf\n3 0 1 2\n", 12, "'inf'");
    expect_ply_refused("0 0 0\n1 0 0\n0 1 1e39\n3 0 1 2\n", 12, "'1e39'");  // a double, beyond float
    expect_ply_refused("0 0 0\n1 abc 0\n0 1 0\n3 0 1 2\n", 11, "'abc'");
    expect_ply_refused("0 0 0\n1 0 0\n0 1 0\n3 0 1 4294967297\n", 13, "'4294967297'");
    expect_ply_refused("0 0 0\n1 0 0\n0 1 0\n3 0 1 2.0\n", 13, "'2.0'");
    expect_ply_refused("0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", 13, "uses vertex 3 of 3");
    expect_ply_refused("0 0 0\n1 0 0\n0 1 0\n2 0 1\n", 13, "2 corners");
}

TEST(StrictNumbersCli, RecordRefusesWithExit2NamingFileLineAndToken) {
    const fs::path dir = fs::temp_directory_path() / ("lsb_strict_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    const fs::path obj = dir / "wrapped.obj";
    std::ofstream(obj) << kTriangle << "f 1 2 4294967297\n";
    const lsb::testing::CliResult r =
        lsb::testing::lsbench("record --scene " + obj.string() + " --out " + (dir / "out").string() + " --res 4");
    lsb::testing::expect_input_error(r, obj.string() + ": OBJ line 4: '4294967297'");
    EXPECT_FALSE(fs::exists(dir / "out" / "primary.rays"));
    std::error_code ec;
    fs::remove_all(dir, ec);
}

}  // namespace
