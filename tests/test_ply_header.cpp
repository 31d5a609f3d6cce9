// io/ply_header.h: the PLY header on its own: the types by both their names and their sizes,
// the elements and typed properties with lists, the record sizes the body reader checks
// against, the body's offset, and the header errors (one line naming the file and the line).
#include <gtest/gtest.h>

#include <string>

#include "core/error.h"
#include "io/ply_header.h"
#include "tests/support/mesh_files.h"

namespace lsb {
namespace {

using namespace lsb::testing;

TEST(PlyHeader, TypesHaveTheSpecsNamesTheSizedNamesAndTheirSizes) {
    const struct {
        const char* spec;
        const char* sized;
        PlyType type;
        std::size_t bytes;
        bool integer;
    } types[] = {{"char", "int8", PlyType::int8, 1, true},         {"uchar", "uint8", PlyType::uint8, 1, true},
                 {"short", "int16", PlyType::int16, 2, true},      {"ushort", "uint16", PlyType::uint16, 2, true},
                 {"int", "int32", PlyType::int32, 4, true},        {"uint", "uint32", PlyType::uint32, 4, true},
                 {"float", "float32", PlyType::float32, 4, false}, {"double", "float64", PlyType::float64, 8, false}};
    for (const auto& t : types) {
        EXPECT_EQ(ply_type_from_name(t.spec), t.type) << t.spec;
        EXPECT_EQ(ply_type_from_name(t.sized), t.type) << t.sized;
        EXPECT_EQ(ply_type_name(t.type), t.spec);
        EXPECT_EQ(ply_type_size(t.type), t.bytes) << t.spec;
        EXPECT_EQ(ply_type_is_integer(t.type), t.integer) << t.spec;
    }
    EXPECT_FALSE(ply_type_from_name("int64"));
    EXPECT_FALSE(ply_type_from_name("Float"));
    EXPECT_FALSE(ply_type_from_name(""));
}

TEST(PlyHeader, ReadsElementsPropertiesListsAndTheBodysOffset) {
    const std::string file = kRichAsciiPly;
    const PlyHeader header = parse_ply_header(file, "rich.ply");
    EXPECT_EQ(header.format, PlyFormat::ascii);
    const std::size_t end = file.find("end_header");
    ASSERT_NE(end, std::string::npos);
    EXPECT_EQ(header.body_offset, file.find('\n', end) + 1);
    const PlyElement* vertex = header.find_element("vertex");
    const PlyElement* face = header.find_element("face");
    ASSERT_NE(vertex, nullptr);
    ASSERT_NE(face, nullptr);
    ASSERT_EQ(header.elements.size(), 3u);
    EXPECT_EQ(header.elements[2].name, "edge");
    EXPECT_EQ(header.find_element("vertices"), nullptr);
    EXPECT_EQ(vertex->count, 5u);
    EXPECT_EQ(face->count, 2u);
    ASSERT_GE(vertex->find_property("x"), 0);
    EXPECT_EQ(vertex->properties[std::size_t(vertex->find_property("x"))].type, PlyType::float32);
    EXPECT_FALSE(vertex->properties[std::size_t(vertex->find_property("x"))].is_list);
    EXPECT_EQ(vertex->find_property("no such"), -1);
    EXPECT_EQ(vertex->find_property("red"), 4);
    const int indices = face->find_property("vertex_indices");
    ASSERT_EQ(indices, 1);
    EXPECT_TRUE(face->properties[std::size_t(indices)].is_list);
    EXPECT_TRUE(ply_type_is_integer(face->properties[std::size_t(indices)].count_type));
}

TEST(PlyHeader, RecordSizesCountAListAsItsCountAlone) {
    const std::string file =
        "ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty double x\nproperty float y\n"
        "property short s\nelement face 1\nproperty list uchar int vertex_indices\nproperty uint flags\nend_header\n";
    const PlyHeader header = parse_ply_header(file, "sizes.ply");
    EXPECT_EQ(header.format, PlyFormat::binary_big_endian);
    EXPECT_EQ(header.body_offset, file.size());
    ASSERT_EQ(header.elements.size(), 2u);
    EXPECT_EQ(header.elements[0].min_binary_record_bytes(), 8u + 4u + 2u);
    EXPECT_EQ(header.elements[0].min_ascii_record_values(), 3u);
    EXPECT_EQ(header.elements[1].min_binary_record_bytes(), 1u + 4u);  // the list's count, no items
    EXPECT_EQ(header.elements[1].properties[0].count_type, PlyType::uint8);
    EXPECT_EQ(header.elements[1].properties[0].type, PlyType::int32);
    EXPECT_EQ(parse_ply_header(replaced(file, "binary_big_endian", "binary_little_endian"), "le.ply").format,
              PlyFormat::binary_little_endian);
}

TEST(PlyHeader, RefusesABadHeaderInOneLineNamingTheFile) {
    const std::string good = "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n";
    ASSERT_NO_THROW(parse_ply_header(good, "good.ply"));
    const struct {
        std::string from, to, says;
    } defects[] = {
        {"ply\n", "plx\n", "not a PLY file"},
        {"format ascii 1.0", "format text 1.0", "unknown PLY format"},
        {"property float x", "property quad x", "unknown property type"},
        {"element vertex 1", "element vertex -1", "not a non-negative integer"},
        {"property float x", "property float x\nproperty float x", "declared twice"},
        {"element vertex 1", "element vertex 1\nelement vertex 2", "declared twice"},
        {"property float x", "property list float int x", "not an integer type"},
        {"element vertex 1\n", "property float y\nelement vertex 1\n", "before any element"},
        {"end_header\n", "end_heade\n", "unknown keyword"},
        {"end_header\n", "", "no 'end_header' line"},
        {"format ascii 1.0\n", "", "no 'format' line"},
    };
    for (const auto& d : defects) {
        const std::string file = replaced(good, d.from, d.to);
        try {
            parse_ply_header(file, "bad.ply");
            ADD_FAILURE() << "no InputError for: " << d.to;
        } catch (const InputError& e) {
            const std::string message = e.what();
            EXPECT_NE(message.find("bad.ply"), std::string::npos) << message;
            EXPECT_NE(message.find(d.says), std::string::npos) << message;
            EXPECT_EQ(message.find('\n'), std::string::npos) << "not one line: " << message;
        }
    }
}

}  // namespace
}  // namespace lsb
