// io/obj_reader.h: OBJ files load (positions, fan-triangulated faces, gzip), with long exponents
// and every valid number form, and the mesh they produce (io/indexed_mesh.h). The number forms
// refused: test_bad_scene_files.cpp.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "io/indexed_mesh.h"
#include "io/obj_reader.h"
#include "io/scene_loader.h"
#include "tests/support/mesh_files.h"
#include "tests/support/temp_files.h"

namespace lsb {
namespace {

using namespace lsb::testing;

TEST(ObjReader, PositionsAndFanTriangulatedFaces) {
    TempDir dir("lsb_test_io");
    const std::string obj =
        "# a quad and a triangle\n"
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 0.5 1.25\n"
        "vt 0 0\nvn 0 0 1\n"
        "g quad\ns 1\n"
        "f 1/1/1 2/1/1 3/1/1 4/1/1\n"
        "g tri\n"
        "f -5//1 -4//1 -1//1\n";  // relative indices: vertices 1, 2, 5
    const Scene scene = load_scene(write_file(dir.file("tiny.obj"), obj));
    expect_quad_and_triangle(scene);
    EXPECT_EQ(scene.name, "tiny");
    expect_quad_and_triangle(load_scene(write_file(dir.file("tiny.obj.gz"), gzipped(obj))));
}

TEST(ObjReader, LongExponentsWithinNineDigitsStillLoad) {
    TempDir dir("lsb_test_io");
    const Scene scene = load_scene(write_file(dir.file("exponents.obj"), "v 0 0 0\nv 1e0 0 0\nv 0 1E-000000000000001 0\n"
                                                                        "v 1e-999999999 0 1\ng e12345678901\nf 1 2 3 4\n"));
    EXPECT_EQ(scene.vertices[2], Vec3(0, 0.1f, 0));
    EXPECT_EQ(scene.vertices[3], Vec3(0, 0, 1));  // underflows to 0, as tinyobjloader reads it
}

// The number forms refused: test_bad_scene_files.cpp.
TEST(ObjReader, EveryValidNumberFormStillLoads) {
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


/// io/indexed_mesh.h, what the readers produce: a polygon is fanned from its first corner
/// (the triangulation scenes/SOURCES.md's counts assume); fewer than 3 corners add nothing.
TEST(IndexedMesh, FansAPolygonFromItsFirstCorner) {
    IndexedMesh mesh;
    const std::uint32_t pentagon[] = {4, 7, 1, 9, 2}, edge[] = {3, 5};
    mesh.add_polygon(pentagon);
    mesh.add_polygon(edge);
    mesh.add_polygon({});
    EXPECT_EQ(mesh.indices, (std::vector<std::uint32_t>{4, 7, 1, 4, 1, 9, 4, 9, 2}));
    EXPECT_EQ(mesh.triangle_count(), 3u);
}

}  // namespace
}  // namespace lsb
