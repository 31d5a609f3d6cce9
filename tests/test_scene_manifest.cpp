// io/scene_manifest.h: the paper's five scenes with three views and lights each, and the four
// bundled meshes as scenes/SOURCES.md gives them (counts, degenerate triangles, bounds), each
// framed by the manifest's views (traced with Embree).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <ostream>
#include <string>
#include <vector>

#include "baselines/embree_accel.h"
#include "io/scene_loader.h"
#include "io/scene_manifest.h"
#include "tests/support/scene_checks.h"

namespace lsb {
namespace {

using namespace lsb::testing;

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

}  // namespace
}  // namespace lsb
