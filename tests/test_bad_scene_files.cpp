// Every bad scene file and scene argument, by one rule: the library refuses it with an InputError
// of one line that names the input and the defect, and `lsbench record` refuses it with exit
// status 2, that same line, and no batch written. The cases are data, grouped by defect; the
// valid files they are cut from load (BaseFilesLoad), so each case fails for its own defect.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <filesystem>
#include <limits>
#include <memory>
#include <ostream>
#include <set>
#include <string>
#include <vector>

#include "core/error.h"
#include "io/scene_loader.h"
#include "tests/support/lsbench_process.h"
#include "tests/support/mesh_files.h"
#include "tests/support/temp_files.h"

namespace lsb {
namespace {

namespace fs = std::filesystem;
using namespace lsb::testing;

struct BadSceneFile {
    std::string name;                  ///< the file's name, its ending chooses the reader
    std::string bytes;
    std::vector<std::string> needles;  ///< what the message must say besides the file's path
};

std::ostream& operator<<(std::ostream& out, const BadSceneFile& c) { return out << c.name; }

const std::string kTriangleObj = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
/// An ASCII PLY of three vertices and one face; `body` is its data, from line 10 on.
std::string three_vertex_ply(const std::string& body) {
    return "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty double z\n"
           "element face 1\nproperty list uchar int vertex_indices\nend_header\n" +
           body;
}

std::vector<BadSceneFile> empty_truncated_and_garbage() {
    const std::string plain = kPlainPly, bin = plain_binary_ply(), rich_bin = rich_binary_ply(false);
    const std::size_t rich_body = rich_bin.find("end_header\n") + 11;
    const std::string gz = gzipped(plain), garbage = random_bytes(4096, 7);
    std::string bad_crc = gz;
    bad_crc[bad_crc.size() - 6] ^= 0x55;  // the CRC-32 trailer
    return {
        {"empty.ply", "", {"not a PLY file"}},
        {"empty.obj", "", {"no faces"}},
        {"empty.ply.gz", "", {"gzip"}},
        {"empty.obj.gz", "", {}},
        {"empty_member.obj.gz", gzipped(""), {"no faces"}},
        {"cut.ply", plain.substr(0, plain.size() - 8), {"declares 2 face records"}},
        {"cut_record.ply", plain.substr(0, plain.size() - 3), {"ends inside face record 1"}},
        {"cut_bin.ply", bin.substr(0, bin.size() - 3), {"face"}},
        {"cut_header.ply", plain.substr(0, 40), {"end_header"}},
        {"truncated_binary.ply", rich_bin.substr(0, rich_body + 50), {}},
        {"truncated_binary_tail.ply", rich_bin.substr(0, rich_bin.size() - 4), {}},
        {"binary_trailing_bytes.ply", rich_bin + "xyz", {}},
        {"garbage.ply", random_bytes(4096, 1), {"not a PLY file"}},
        {"garbage_rich.ply", garbage, {}},
        {"ply_then_garbage.ply", "ply\n" + garbage, {}},
        {"garbage_body.ply", replaced(plain, "0 0 0\n1 0 0", "0 0 0\n\x01\xfe\x7f 0 0"), {"is not a valid float"}},
        {"garbage.obj", random_bytes(4096, 2), {}},
        {"garbage13.obj", random_bytes(4096, 13), {}},
        {"text.obj", "this is not an OBJ file\nat all\n", {"no faces"}},
        {"no_faces.obj", kTriangleObj, {}},
        {"garbage.obj.gz", random_bytes(512, 3), {"not a gzip file"}},
        {"garbage.ply.gz", random_bytes(2048, 11), {"gzip"}},
        {"magic_then_garbage.ply.gz", "\x1f\x8b" + random_bytes(2048, 11), {}},
        {"cut.ply.gz", gz.substr(0, gz.size() / 2), {"truncated gzip"}},
        {"bad_crc.ply.gz", bad_crc, {}},
        {"trailing.ply.gz", gz + "junk", {"trailing"}},
    };
}

std::vector<BadSceneFile> ply_headers_that_lie() {
    const std::string plain = kPlainPly, rich = kRichAsciiPly, rich_bin = rich_binary_ply(false);
    const std::string doubles =
        replaced(replaced(replaced(plain_binary_ply(), "float x", "double x"), "float y", "double y"), "float z",
                 "double z");
    return {
        {"more_vertices.ply", replaced(plain, "vertex 5", "vertex 6"), {"vertex"}},
        {"more_vertices_rich.ply", replaced(rich, "element vertex 5", "element vertex 6"), {}},
        {"binary_more_vertices_than_data.ply", replaced(rich_bin, "element vertex 5", "element vertex 6"), {}},
        {"fewer_faces.ply", replaced(plain, "face 2", "face 1"), {"more data after the last element"}},
        {"trailing_data.ply", rich + "1 2 3\n", {}},
        {"absurd_faces.ply", replaced(plain, "face 2", "face 3000000000"), {"more than the"}},
        {"absurd_vertices_bin.ply", replaced(plain_binary_ply(), "vertex 5", "vertex 4000000000"), {"more than the"}},
        {"huge_vertex_count.ply", replaced(rich, "element vertex 5", "element vertex 18446744073709551615"), {}},
        {"huge_face_count_binary.ply", replaced(rich_bin, "element face 2", "element face 4000000000"), {}},
        {"count_overflow.ply", replaced(rich, "element vertex 5", "element vertex 99999999999999999999999"), {}},
        {"doubles_declared.ply", doubles, {}},
        {"int_declared.ply", replaced(plain, "float y", "int y"), {"is not a valid int"}},
        {"unknown_type.ply", replaced(plain, "float z", "float3 z"), {"unknown property type"}},
        {"unknown_type_rich.ply", replaced(rich, "property uchar red", "property uchar24 red"), {}},
        {"float_indices.ply", replaced(plain, "uchar int", "uchar float"), {"not a list of integers"}},
        {"float_indices_rich.ply",
         replaced(rich, "property list uchar int vertex_indices", "property list uchar float vertex_indices"), {}},
        {"float_list_count.ply",
         replaced(rich, "property list uchar int vertex_indices", "property list float int vertex_indices"), {}},
        {"no_end_header.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n", {}},
        {"no_format.ply", "ply\nelement vertex 0\nend_header\n", {}},
        {"no_faces.ply",
         "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
         "end_header\n0 0 0\n",
         {}},
        {"no_z.ply", replaced(rich, "property float z\n", ""), {}},
        {"list_coordinate.ply", replaced(rich, "property float x\n", "property list uchar float x\n"), {}},
        {"unknown_format.ply", replaced(rich, "format ascii 1.0", "format binary_middle_endian 1.0"), {}},
        {"unknown_keyword.ply", replaced(rich, "comment", "commentary"), {}},
    };
}

std::vector<BadSceneFile> faces_that_are_not_faces() {
    const std::string plain = kPlainPly, rich = kRichAsciiPly, quad = kQuadObj;
    return {
        {"index.ply", replaced(plain, "3 0 1 4", "3 0 1 5"), {"uses vertex 5 of 5"}},
        {"negative.ply", replaced(plain, "3 0 1 4", "3 0 -1 4"), {"uses vertex -1"}},
        {"face_index_out_of_range.ply", replaced(rich, "0 3 0 1 4", "0 3 0 1 5"), {}},
        {"negative_face_index.ply", replaced(rich, "0 3 0 1 4", "0 3 0 -1 4"), {}},
        {"two_corner_face.ply", replaced(rich, "0 3 0 1 4", "0 2 0 1 4"), {}},
        {"uchar_out_of_range.ply", replaced(rich, "0.5 9 0.5 1.25e0 3", "0.5 9 0.5 1.25e0 300"), {}},
        {"index.obj", replaced(quad, "f 1 2 3 4", "f 1 2 3 5"), {"uses vertex 5 of 4"}},
        {"relative.obj", replaced(quad, "f 1 2 3 4", "f -1 -2 -5"), {"uses vertex"}},
        {"index_out_of_range.obj", kTriangleObj + "f 1 2 4\n", {}},
        {"relative_index_out_of_range.obj", kTriangleObj + "f 1 2 -4\n", {}},
        {"zero_index.obj", kTriangleObj + "f 0 1 2\n", {}},
    };
}

/// Coordinates that are not finite floats, in every reader.
std::vector<BadSceneFile> coordinates_that_are_not_numbers() {
    const std::string plain = kPlainPly, rich = kRichAsciiPly, quad = kQuadObj;
    return {
        {"nan.ply", replaced(plain, "0.5 0.5 1", "0.5 nan 1"), {"NaN or infinite"}},
        {"inf.ply", replaced(plain, "0.5 0.5 1", "0.5 inf 1"), {"NaN or infinite"}},
        {"overflow.ply", replaced(plain, "0.5 0.5 1", "0.5 1e39 1"), {"'1e39' is not a valid float"}},
        {"nan_coordinate.ply", replaced(rich, "0.5 9 0.5 1.25e0 3", "0.5 9 nan 1.25e0 3"), {}},
        {"inf_coordinate.ply", replaced(rich, "0.5 9 0.5 1.25e0 3", "0.5 9 1e39 1.25e0 3"), {}},
        {"not_a_number.ply", replaced(rich, "0.5 9 0.5 1.25e0 3", "0.5 9 0.5z 1.25e0 3"), {}},
        {"nan_bin.ply", plain_binary_ply(std::numeric_limits<float>::quiet_NaN()), {"NaN or infinite"}},
        {"inf_bin.ply", plain_binary_ply(-std::numeric_limits<float>::infinity()), {"NaN or infinite"}},
        {"overflow.obj", replaced(quad, "v 1 1 0", "v 1 1e39 0"), {"NaN or infinite"}},
        // tinyobjloader overflows an int on this exponent (UBSan, tests/fuzz) or reads it as 0.
        {"overlong_exponent.obj", "v 0 0 0\nv 1 0 0\nv 0 1e2147483648 0\nf 1 2 3\n", {}},
        {"overlong_exponent_vn.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1.E-00009999999999\nf 1 2 3\n", {}},
    };
}

/// Strict numbers: every OBJ `v` coordinate and `f` index, and every ASCII PLY coordinate and
/// face index, is a number, or the message names the line and the token. tinyobjloader alone
/// reads `nan`, `inf` and words as 0 and wraps indices beyond 32 bits into range, so such a
/// file used to load silently as another scene.
std::vector<BadSceneFile> tokens_that_are_not_numbers() {
    std::vector<BadSceneFile> cases;
    auto obj = [&](const std::string& body, int line, const std::string& token) {
        cases.push_back({"strict" + std::to_string(cases.size()) + ".obj", kTriangleObj + body,
                         {"line " + std::to_string(line) + ":", "'" + token + "'"}});
    };
    for (const char* token : {"nan", "NaN", "inf", "-inf", "infinity", "abc", "1.5e", "1e+", "0x10", "1,5", "--1", "1.0f",
                              "+", ".", "e5"})
        obj(std::string("v 0 ") + token + " 0\nf 1 2 3\n", 4, token);
    obj("v 1e39 0 0\nf 1 2 3\n", 4, "1e39");  // finite as a double, beyond float's range
    obj("v -3.5e38 0 0\nf 1 2 3\n", 4, "-3.5e38");
    obj("v 1 2\nf 1 2 3\n", 4, "v 1 2");        // a coordinate missing
    obj("f 1 2 4294967297\n", 4, "4294967297");  // wrapped to 1 before
    for (const char* token : {"-4294967295", "2147483648", "abc", "3.0", "0", "3/1/1/1"})
        obj(std::string("f 1 2 ") + token + "\n", 4, token);
    obj("f 1/1 2/x 3/3\n", 4, "2/x");
    obj("f /1 2 3\n", 4, "/1");
    obj("f 1 2\n", 4, "f 1 2");  // fewer than three corners
    obj("f\n", 4, "f");
    cases.push_back({"line_ends.obj", "# comment\r\nv 0 0 0\r\nv 1 0 0\rv 0 nan 0\nf 1 2 3\n", {"line 4:", "'nan'"}});
    auto ply = [&](const std::string& body, int line, const std::string& token) {
        cases.push_back({"strict" + std::to_string(cases.size()) + ".ply", three_vertex_ply(body),
                         {"line " + std::to_string(line), token}});
    };
    // The header is 9 lines: the body starts at line 10.
    ply("0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n", 11, "'nan'");
    ply("0 0 0\n1 0 0\n0 1 inf\n3 0 1 2\n", 12, "'inf'");
    ply("0 0 0\n1 0 0\n0 1 1e39\n3 0 1 2\n", 12, "'1e39'");  // a double, beyond float
    ply("0 0 0\n1 abc 0\n0 1 0\n3 0 1 2\n", 11, "'abc'");
    ply("0 0 0\n1 0 0\n0 1 0\n3 0 1 4294967297\n", 13, "'4294967297'");
    ply("0 0 0\n1 0 0\n0 1 0\n3 0 1 2.0\n", 13, "'2.0'");
    ply("0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", 13, "uses vertex 3 of 3");
    ply("0 0 0\n1 0 0\n0 1 0\n2 0 1\n", 13, "2 corners");
    return cases;
}

std::vector<BadSceneFile> all_bad_scene_files() {
    std::vector<BadSceneFile> all;
    for (auto group : {empty_truncated_and_garbage(), ply_headers_that_lie(), faces_that_are_not_faces(),
                       coordinates_that_are_not_numbers(), tokens_that_are_not_numbers()})
        all.insert(all.end(), group.begin(), group.end());
    return all;
}

/// The rule, for a scene argument `arg` (a path or a name): load_scene throws an InputError of
/// one line naming `arg` and every needle; `lsbench record` exits 2 with that line and writes
/// no batch.
void expect_scene_refused(const std::string& arg, const std::vector<std::string>& needles, const fs::path& out) {
    std::string message;
    try {
        load_scene(arg);
        ADD_FAILURE() << "load_scene accepted " << arg;
    } catch (const InputError& e) {
        message = e.what();
    } catch (const std::exception& e) {
        ADD_FAILURE() << "expected InputError for " << arg << ", got: " << e.what();
    }
    EXPECT_EQ(message.find('\n'), std::string::npos) << "message is not one line: " << message;
    if (!arg.empty()) {
        EXPECT_NE(message.find(arg), std::string::npos) << "message does not name the input: " << message;
    }
    for (const auto& needle : needles) EXPECT_NE(message.find(needle), std::string::npos) << message;

    const CliResult r = lsbench("record --scene '" + arg + "' --out " + out.string() + " --res 8 --bounces 0");
    expect_input_error(r, message);
    EXPECT_FALSE(fs::exists(out / "primary.rays"));
}

class BadSceneFiles : public ::testing::TestWithParam<BadSceneFile> {};

TEST_P(BadSceneFiles, AreRefusedNamingFileAndDefect) {
    TempDir dir("lsb_bad_scene");
    const BadSceneFile& c = GetParam();
    expect_scene_refused(write_file(dir / c.name, c.bytes), c.needles, dir / "out");
}

INSTANTIATE_TEST_SUITE_P(All, BadSceneFiles, ::testing::ValuesIn(all_bad_scene_files()), [](const auto& info) {
    std::string name = info.param.name;
    for (char& ch : name) {
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
    }
    return name;
});

TEST(BadSceneFiles, NamesAreUniqueAndBaseFilesLoad) {
    std::set<std::string> names;
    for (const auto& c : all_bad_scene_files()) EXPECT_TRUE(names.insert(c.name).second) << c.name;
    TempDir dir("lsb_bad_scene");
    for (const auto& [name, bytes] :
         std::vector<std::pair<std::string, std::string>>{{"plain.ply", kPlainPly},
                                                          {"plain_bin.ply", plain_binary_ply()},
                                                          {"rich.ply", kRichAsciiPly},
                                                          {"rich_bin.ply", rich_binary_ply(false)},
                                                          {"rich.ply.gz", gzipped(kRichAsciiPly)},
                                                          {"quad.obj", kQuadObj},
                                                          {"triangle.obj", kTriangleObj + "f 1 2 3\n"},
                                                          {"three.ply", three_vertex_ply("0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")}}) {
        SCOPED_TRACE(name);
        const std::string path = write_file(dir / name, bytes);
        EXPECT_NO_THROW(load_scene(path));
        const CliResult ok = lsbench("record --scene " + path + " --out " + (dir / "out").string() + " --res 8 --bounces 0");
        EXPECT_EQ(ok.status, 0) << ok.err;
    }
}

TEST(BadSceneArguments, MissingUnreadableAndUnknownFormsAreRefused) {
    TempDir dir("lsb_bad_scene");
    expect_scene_refused(dir.file("missing.ply"), {"no such file"}, dir / "out");
    expect_scene_refused(dir.file("missing.obj.gz"), {"no such file"}, dir / "out");
    fs::create_directories(dir / "folder.ply");  // unreadable for anyone, root included
    expect_scene_refused(dir.file("folder.ply"), {"is a directory"}, dir / "out");
    fs::create_directories(dir / "folder.obj");
    expect_scene_refused(dir.file("folder.obj"), {"directory"}, dir / "out");
    expect_scene_refused(write_file(dir / "mesh.stl", "solid"), {".obj.gz"}, dir / "out");
    expect_scene_refused("bunnyy", {".ply.gz"}, dir / "out");
    expect_scene_refused("", {"sphereflake:L", "sparse:F"}, dir / "out");
    for (const char* bad : {"sphereflake:8", "sphereflake:-1", "sphereflake:", "sphereflake:x", "sphereflake:6x",
                            "sphereflake:+3", "sphereflake:99999999999"})
        expect_scene_refused(bad, {"0 to 7"}, dir / "out");
    for (const char* bad : {"sparse:0", "sparse:1.5", "sparse:abc", "sparse:", "sparse:nan", "sparse:0.5x", "sparse:-0.5",
                            "sparse:+0.5", "sparse:1e-2", "sparse:inf", "sparse:1.0000001", "sparse: 0.5", "sparse:0x0.8"})
        expect_scene_refused(bad, {"(0, 1]"}, dir / "out");
}

TEST(BadSceneArguments, FileWithoutReadPermission) {
    TempDir dir("lsb_bad_scene");
    const std::string file = write_file(dir / "locked.ply", kPlainPly);
    ::chmod(file.c_str(), 0);
    if (::access(file.c_str(), R_OK) == 0)  // root reads it anyway
        GTEST_SKIP() << "running as root: chmod 000 does not block reads (the folder cases cover unreadable paths)";
    expect_scene_refused(file, {"cannot open"}, dir / "out");
}

}  // namespace
}  // namespace lsb
