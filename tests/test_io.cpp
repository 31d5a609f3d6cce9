// Scene loading: the bundled scenes as scenes/SOURCES.md describes them, the SPD sphereflake,
// the PLY and OBJ readers on valid small files written here and on random corruptions, and the
// manifest's camera views traced with Embree. Files refused by rule: test_bad_scene_files.cpp.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <ostream>
#include <random>
#include <string>
#include <vector>

#include "baselines/embree_accel.h"
#include "core/error.h"
#include "io/obj_reader.h"
#include "io/scene_loader.h"
#include "io/scene_manifest.h"
#include "io/sphereflake.h"
#include "tests/support/mesh_files.h"
#include "tests/support/temp_files.h"

namespace lsb {
namespace {

namespace fs = std::filesystem;
using namespace lsb::testing;

// ---------------------------------------------------------------------------------------------
// Helpers

/// load_scene must refuse the file with an InputError whose one-line message names it.
void expect_input_error(const std::string& arg, const std::string& expected_part = "") {
    try {
        load_scene(arg);
        ADD_FAILURE() << "no InputError for " << arg;
    } catch (const InputError& e) {
        const std::string message = e.what();
        EXPECT_NE(message.find(arg), std::string::npos) << "message does not name the input: " << message;
        EXPECT_EQ(message.find('\n'), std::string::npos) << "message is not one line: " << message;
        if (!expected_part.empty()) {
            EXPECT_NE(message.find(expected_part), std::string::npos) << "message: " << message;
        }
    } catch (const std::exception& e) {
        ADD_FAILURE() << "expected InputError for " << arg << ", got: " << e.what();
    }
}

void expect_vec_near(Vec3 actual, Vec3 expected, double relative, const std::string& what) {
    for (int a = 0; a < 3; ++a)
        EXPECT_NEAR(actual[a], expected[a], relative * std::max(1.0, double(std::fabs(expected[a])))) << what << " axis " << a;
}

std::size_t degenerate_count(const Scene& scene) {
    std::size_t n = 0;
    for (std::uint8_t d : scene.degenerate) n += d;
    return n;
}

/// Union of the sphere bounds only (the scene bounds also hold the floor square).
Aabb sphere_union(const Scene& scene) {
    Aabb box;
    for (const Sphere& s : scene.spheres) box.extend(sphere_bounds(s));
    return box;
}

// ---------------------------------------------------------------------------------------------
// The manifest's views, traced

struct ViewCoverage {
    double hit = 0;     ///< fraction of the pixels that hit anything
    double sphere = 0;  ///< fraction that hit a sphere
};

ViewCoverage trace_view(const Scene& scene, const Accel& accel, const Camera& view, int res = 32) {
    std::vector<Ray> rays;
    for (int y = 0; y < res; ++y)
        for (int x = 0; x < res; ++x) rays.push_back(view.primary_ray(x, y, res));
    std::vector<Hit> hits(rays.size());
    accel.intersect(rays, hits, nullptr);
    ViewCoverage c;
    for (const Hit& h : hits) {
        c.hit += h.found();
        c.sphere += h.found() && scene.is_sphere(h.prim);
    }
    c.hit /= double(hits.size());
    c.sphere /= double(hits.size());
    return c;
}

/// An object must be framed (hit by at least 20% of the pixels, missed by at least 5%); an
/// interior view must stand inside the scene and see walls almost everywhere.
void expect_views_frame_scene(const Scene& scene, const ManifestScene& entry) {
    ASSERT_EQ(scene.views.size(), 3u);
    ASSERT_EQ(scene.lights.size(), 3u);
    auto accel = make_embree_accel();
    accel->build(scene, {});
    for (std::size_t v = 0; v < scene.views.size(); ++v) {
        SCOPED_TRACE("view " + std::to_string(v));
        const ViewCoverage c = trace_view(scene, *accel, scene.views[v]);
        std::printf("[ view     ] %s view %zu: %.1f%% of the pixels hit\n", scene.name.c_str(), v, 100.0 * c.hit);
        if (entry.interior) {
            EXPECT_TRUE(scene.bounds.contains(scene.views[v].eye));
            EXPECT_GE(c.hit, 0.95);
        } else {
            EXPECT_GE(c.hit, 0.20);
            EXPECT_LE(c.hit, 0.95);
        }
    }
    for (const Vec3& light : scene.lights) {
        EXPECT_TRUE(is_finite(light));
        if (entry.interior) {
            EXPECT_TRUE(scene.bounds.contains(light));
        }
    }
}

// ---------------------------------------------------------------------------------------------
// The four bundled meshes, as scenes/SOURCES.md gives them

struct BundledMesh {
    const char* name;
    std::uint32_t triangles;
    std::size_t vertices;
    std::size_t degenerate;  ///< zero-area triangles, scenes/SOURCES.md
    Vec3 lo, hi;
};

const BundledMesh kBundledMeshes[] = {
    {"bunny", 69451, 35947, 0, Vec3(-0.0946899f, 0.0329874f, -0.0618736f), Vec3(0.0610091f, 0.187321f, 0.0587997f)},
    {"dragon", 871414, 437645, 108, Vec3(-0.108324f, 0.0527295f, -0.0504143f), Vec3(0.0965662f, 0.197173f, 0.0412075f)},
    {"sponza", 66454, 39999, 1, Vec3(-17.40276f, -0.906689f, -7.798512f), Vec3(17.41724f, 15.653312f, 7.801489f)},
    {"conference", 331179, 194399, 53627, Vec3(-1020.13f, -2.7924f, -1055.66f), Vec3(1685.81f, 650.293f, 668.489f)},
};

/// Names the parameter in gtest and CTest output instead of dumping its bytes.
void PrintTo(const BundledMesh& mesh, std::ostream* out) { *out << mesh.name; }

class BundledMeshScene : public ::testing::TestWithParam<BundledMesh> {};

// One load per scene (the dragon is 34 MB of ASCII), then every property of it.
TEST_P(BundledMeshScene, MatchesSourcesMdAndItsViewsFrameIt) {
    const BundledMesh& expected = GetParam();
    const auto start = std::chrono::steady_clock::now();
    const Scene scene = load_scene(expected.name);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    RecordProperty("load_seconds", std::to_string(seconds));
    std::printf("[ load     ] %s: %.2f s\n", expected.name, seconds);

    EXPECT_EQ(scene.name, expected.name);
    EXPECT_EQ(scene.triangle_count(), expected.triangles);
    EXPECT_EQ(scene.vertices.size(), expected.vertices);
    EXPECT_EQ(scene.sphere_count(), 0u);
    EXPECT_EQ(degenerate_count(scene), expected.degenerate);
    expect_vec_near(scene.bounds.lo, expected.lo, 1e-5, "bounds.lo");
    expect_vec_near(scene.bounds.hi, expected.hi, 1e-5, "bounds.hi");
    EXPECT_NE(scene.hash, 0u);

    const ManifestScene* entry = find_manifest_scene(expected.name);
    ASSERT_NE(entry, nullptr);
    expect_views_frame_scene(scene, *entry);
}

INSTANTIATE_TEST_SUITE_P(Bundled, BundledMeshScene, ::testing::ValuesIn(kBundledMeshes),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(SceneManifest, HoldsThePapersFiveScenesWithThreeViewsAndLightsEach) {
    std::vector<std::string> names;
    for (const ManifestScene& s : scene_manifest()) {
        names.emplace_back(s.name);
        EXPECT_EQ(s.views.size(), 3u);
        EXPECT_EQ(s.lights.size(), 3u);
        EXPECT_EQ(s.file.empty(), s.sphereflake_level >= 0) << s.name;
    }
    EXPECT_EQ(names, (std::vector<std::string>{"bunny", "dragon", "sphereflake", "sponza", "conference"}));
    EXPECT_EQ(find_manifest_scene("bunnyy"), nullptr);
}

TEST(SceneDir, FollowsLsbSceneDir) {
    const char* old = std::getenv("LSB_SCENE_DIR");
    const std::string saved = old ? old : "";
    ::setenv("LSB_SCENE_DIR", "/some/where", 1);
    EXPECT_EQ(scene_dir(), "/some/where");
    ::unsetenv("LSB_SCENE_DIR");
    EXPECT_FALSE(scene_dir().empty());
    if (old) ::setenv("LSB_SCENE_DIR", saved.c_str(), 1);
}

TEST(SceneDir, MissingManifestFileIsAClearError) {
    const char* old = std::getenv("LSB_SCENE_DIR");
    const std::string saved = old ? old : "";
    TempDir dir("lsb_test_io");
    ::setenv("LSB_SCENE_DIR", dir.file("").c_str(), 1);
    expect_input_error("bunny", "LSB_SCENE_DIR");
    if (old) ::setenv("LSB_SCENE_DIR", saved.c_str(), 1);
    else ::unsetenv("LSB_SCENE_DIR");
}

// ---------------------------------------------------------------------------------------------
// The SPD sphereflake

TEST(Sphereflake, SphereCountsAreSumsOfPowersOfNine) {
    const std::pair<int, std::size_t> expected[] = {{0, 1}, {1, 10}, {2, 91}, {3, 820}, {4, 7381}, {6, 597871}};
    for (const auto& [level, count] : expected) {
        const Scene scene = load_scene("sphereflake:" + std::to_string(level));
        EXPECT_EQ(scene.sphere_count(), count) << "level " << level;
        EXPECT_EQ(sphereflake_sphere_count(level), count);
        EXPECT_EQ(scene.name, "sphereflake:" + std::to_string(level));
    }
}

TEST(Sphereflake, Level6UnionOfSpheresMatchesTheReference) {
    const Scene scene = load_scene("sphereflake");
    EXPECT_EQ(scene.name, "sphereflake");
    EXPECT_EQ(scene.sphere_count(), 597871u);
    const Aabb box = sphere_union(scene);
    expect_vec_near(box.lo, Vec3(-0.941988f, -0.941988f, -0.5f), 1e-5, "level 6 lo");
    expect_vec_near(box.hi, Vec3(0.955161f, 0.955161f, 0.834781f), 1e-5, "level 6 hi");
}

TEST(Sphereflake, Level4UnionOfSpheresMatchesTheReference) {
    const Aabb box = sphere_union(load_scene("sphereflake:4"));
    expect_vec_near(box.lo, Vec3(-0.937166f, -0.937166f, -0.5f), 1e-5, "level 4 lo");
    expect_vec_near(box.hi, Vec3(0.950805f, 0.950805f, 0.830567f), 1e-5, "level 4 hi");
}

TEST(Sphereflake, RootThenFirstChildAtTheSpdPosition) {
    const Scene scene = load_scene("sphereflake:1");
    expect_vec_near(scene.spheres[0].center, Vec3(0, 0, 0), 1e-7, "root");
    EXPECT_FLOAT_EQ(scene.spheres[0].radius, 0.5f);
    expect_vec_near(scene.spheres[1].center, Vec3(0.272166f, 0.272166f, 0.544331f), 1e-6, "first child");
    EXPECT_FLOAT_EQ(scene.spheres[1].radius, 1.0f / 6.0f);
    for (std::size_t i = 1; i < 10; ++i) {
        // Every child touches its parent: distance 2/3 from the origin.
        EXPECT_NEAR(length(scene.spheres[i].center), 2.0 / 3.0, 1e-6) << "child " << i;
        EXPECT_FLOAT_EQ(scene.spheres[i].radius, 1.0f / 6.0f);
    }
}

TEST(Sphereflake, IsDepthFirstWithEachSphereBeforeItsChildren) {
    const Scene scene = load_scene("sphereflake:2");
    // root, child 0, its 9 children, child 1, ...
    EXPECT_FLOAT_EQ(scene.spheres[1].radius, 1.0f / 6.0f);
    for (std::size_t i = 2; i < 11; ++i) EXPECT_FLOAT_EQ(scene.spheres[i].radius, 1.0f / 18.0f) << i;
    EXPECT_FLOAT_EQ(scene.spheres[11].radius, 1.0f / 6.0f);
    // Grandchildren touch their parent, child 0.
    for (std::size_t i = 2; i < 11; ++i)
        EXPECT_NEAR(length(scene.spheres[i].center - scene.spheres[1].center), 1.0 / 6.0 + 1.0 / 18.0, 1e-6) << i;
}

TEST(Sphereflake, HasTheSpdFloorSquareAsTwoTriangles) {
    const Scene scene = load_scene("sphereflake:0");
    ASSERT_EQ(scene.triangle_count(), 2u);
    for (const Triangle& t : scene.triangles)
        for (Vec3 p : {t.a, t.b, t.c}) {
            EXPECT_EQ(p.z, -0.5f);
            EXPECT_EQ(std::fabs(p.x), 12.0f);
            EXPECT_EQ(std::fabs(p.y), 12.0f);
        }
    EXPECT_EQ(degenerate_count(scene), 0u);
    EXPECT_GT(triangle_normal(scene.triangles[0]).z, 0.0f);  // counter-clockwise seen from above
    expect_vec_near(scene.bounds.lo, Vec3(-12, -12, -0.5f), 1e-7, "bounds lo");
}

TEST(Sphereflake, UsesTheSpdCameraAndLightsAtEveryLevel) {
    for (const char* arg : {"sphereflake", "sphereflake:3"}) {
        const Scene scene = load_scene(arg);
        ASSERT_EQ(scene.views.size(), 3u);
        EXPECT_EQ(scene.views[0].eye, Vec3(2.1f, 1.3f, 1.7f));
        EXPECT_EQ(scene.views[0].target, Vec3(0, 0, 0));
        EXPECT_EQ(scene.views[0].up, Vec3(0, 0, 1));
        EXPECT_EQ(scene.views[0].fov_y_deg, 45.0f);
        ASSERT_EQ(scene.lights.size(), 3u);
        EXPECT_EQ(scene.lights[0], Vec3(4, 3, 2));
        EXPECT_EQ(scene.lights[1], Vec3(1, -4, 4));
        EXPECT_EQ(scene.lights[2], Vec3(-3, 1, 5));
    }
}

TEST(Sphereflake, ViewsFrameTheSpheres) {
    const Scene scene = load_scene("sphereflake");
    auto accel = make_embree_accel();
    accel->build(scene, {});
    for (std::size_t v = 0; v < scene.views.size(); ++v) {
        // The floor fills most views, so framing is judged on the spheres.
        const ViewCoverage c = trace_view(scene, *accel, scene.views[v]);
        std::printf("[ view     ] sphereflake view %zu: %.1f%% of the pixels hit a sphere, %.1f%% anything\n", v,
                    100.0 * c.sphere, 100.0 * c.hit);
        EXPECT_GE(c.sphere, 0.20) << "view " << v;
        EXPECT_GE(1.0 - c.sphere, 0.05) << "view " << v;
    }
}

TEST(Sphereflake, Level7IsAccepted) {  // the levels refused: test_bad_scene_files.cpp
    EXPECT_EQ(load_scene("sphereflake:7").sphere_count(), 5380840u);
}

// ---------------------------------------------------------------------------------------------
// PLY

void expect_quad_and_triangle(const Scene& scene) {
    ASSERT_EQ(scene.vertices.size(), 5u);
    EXPECT_EQ(scene.vertices[2], Vec3(1, 1, 0));
    EXPECT_EQ(scene.vertices[4], Vec3(0.5f, 0.5f, 1.25f));
    // The quad is fanned from its first corner.
    EXPECT_EQ(scene.indices, (std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3, 0, 1, 4}));
}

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

TEST(GzipFile, ConcatenatedMembersAreOneStream) {
    TempDir dir("lsb_test_io");
    const std::string half1 = gzipped(std::string(kRichAsciiPly).substr(0, 100));
    const std::string half2 = gzipped(std::string(kRichAsciiPly).substr(100));
    expect_quad_and_triangle(load_scene(write_file(dir.file("members.ply.gz"), half1 + half2)));
}

// ---------------------------------------------------------------------------------------------
// OBJ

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

}  // namespace
}  // namespace lsb
