#include "tests/support/mesh_files.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>

namespace lsb::testing {
namespace {

template <class T>
void append_binary(std::string& out, T value, bool big_endian = false) {
    char bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    if (big_endian) std::reverse(bytes, bytes + sizeof(T));
    out.append(bytes, sizeof(T));
}

}  // namespace

void expect_quad_and_triangle(const Scene& scene) {
    ASSERT_EQ(scene.vertices.size(), 5u);
    EXPECT_EQ(scene.vertices[2], Vec3(1, 1, 0));
    EXPECT_EQ(scene.vertices[4], Vec3(0.5f, 0.5f, 1.25f));
    // The quad is fanned from its first corner.
    EXPECT_EQ(scene.indices, (std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3, 0, 1, 4}));
}

const char* const kRichAsciiPly =
    "ply\n"
    "format ascii 1.0\n"
    "comment a quad and a triangle, with extra properties to skip\n"
    "element vertex 5\n"
    "property float x\n"
    "property float nx\n"
    "property float y\n"
    "property float z\n"
    "property uchar red\n"
    "element face 2\n"
    "property uchar flags\n"
    "property list uchar int vertex_indices\n"
    "element edge 1\n"
    "property int vertex1\n"
    "property list uchar float weights\n"
    "end_header\n"
    "0 9 0 0 255\n"
    "1 9 0 0 0\n"
    "1 9 1 0 7\n"
    "0 9 1 0 1\n"
    "0.5 9 0.5 1.25e0 3\n"
    "7 4 0 1 2 3\n"
    "0 3 0 1 4\n"
    "0 2 0.5 0.25\n";

std::string rich_binary_ply(bool big_endian) {
    std::string out = std::string("ply\nformat ") + (big_endian ? "binary_big_endian" : "binary_little_endian") +
                      " 1.0\n"
                      "element vertex 5\n"
                      "property double x\n"
                      "property short s\n"
                      "property double y\n"
                      "property list uchar float extra\n"
                      "property double z\n"
                      "property uint u\n"
                      "element face 2\n"
                      "property list uchar uint vertex_index\n"
                      "property float quality\n"
                      "end_header\n";
    const double xyz[5][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5, 0.5, 1.25}};
    for (const auto& v : xyz) {
        append_binary<double>(out, v[0], big_endian);
        append_binary<std::int16_t>(out, -3, big_endian);
        append_binary<double>(out, v[1], big_endian);
        append_binary<std::uint8_t>(out, 2, big_endian);
        append_binary<float>(out, 1.5f, big_endian);
        append_binary<float>(out, 2.5f, big_endian);
        append_binary<double>(out, v[2], big_endian);
        append_binary<std::uint32_t>(out, 0xdeadbeefu, big_endian);
    }
    append_binary<std::uint8_t>(out, 4, big_endian);
    for (std::uint32_t i : {0u, 1u, 2u, 3u}) append_binary<std::uint32_t>(out, i, big_endian);
    append_binary<float>(out, 0.5f, big_endian);
    append_binary<std::uint8_t>(out, 3, big_endian);
    for (std::uint32_t i : {0u, 1u, 4u}) append_binary<std::uint32_t>(out, i, big_endian);
    append_binary<float>(out, 0.5f, big_endian);
    return out;
}

const char* const kPlainPly =
    "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\nproperty float z\n"
    "element face 2\nproperty list uchar int vertex_indices\nend_header\n"
    "0 0 0\n1 0 0\n1 1 0\n0 1 0\n0.5 0.5 1\n4 0 1 2 3\n3 0 1 4\n";

std::string plain_binary_ply(float first_x) {
    std::string s =
        "ply\nformat binary_little_endian 1.0\nelement vertex 5\nproperty float x\nproperty float y\n"
        "property float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n";
    const float xyz[5][3] = {{first_x, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5f, 0.5f, 1}};
    s.append(reinterpret_cast<const char*>(xyz), sizeof xyz);
    const std::int32_t quad[4] = {0, 1, 2, 3}, tri[3] = {0, 1, 4};
    s += char(4);
    s.append(reinterpret_cast<const char*>(quad), sizeof quad);
    s += char(3);
    s.append(reinterpret_cast<const char*>(tri), sizeof tri);
    return s;
}

const char* const kQuadObj = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";

std::string replaced(std::string s, const std::string& from, const std::string& to) {
    const auto at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return at == std::string::npos ? s : s.replace(at, from.size(), to);
}

}  // namespace lsb::testing
