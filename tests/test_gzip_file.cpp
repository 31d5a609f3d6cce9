// io/gzip_file.h: a file of concatenated gzip members reads as one stream.
#include <gtest/gtest.h>

#include <string>

#include "io/gzip_file.h"
#include "io/scene_loader.h"
#include "tests/support/mesh_files.h"
#include "tests/support/temp_files.h"

namespace lsb {
namespace {

using namespace lsb::testing;

TEST(GzipFile, ConcatenatedMembersAreOneStream) {
    TempDir dir("lsb_test_io");
    const std::string half1 = gzipped(std::string(kRichAsciiPly).substr(0, 100));
    const std::string half2 = gzipped(std::string(kRichAsciiPly).substr(100));
    expect_quad_and_triangle(load_scene(write_file(dir.file("members.ply.gz"), half1 + half2)));
}

}  // namespace
}  // namespace lsb
