// The generated scene `sparse:F` (io/sparse_scene.h): F changes only the emptiness, never the
// primitive count or the root box; the scene is the same bits on every load and every platform.
// The arguments refused: test_bad_scene_files.cpp, with every other bad scene argument.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "io/scene_loader.h"
#include "io/sparse_scene.h"
#include "tests/support/lsbench_process.h"
#include "tests/support/temp_files.h"

namespace lsb {
namespace {

using namespace lsb::testing;

/// The fills of the study's plan (harness/plans/where-linespace-pays.csv).
const std::vector<std::string> kPlanFills = {"0.01", "0.03", "0.1", "0.3", "1.0"};

/// The block (x + 16 y + 256 z) of a triangle's centroid.
std::uint32_t block_of(const Triangle& t) {
    const Vec3 c = (t.a + t.b + t.c) / 3.0f;
    const auto cell = [](float v) { return std::uint32_t(std::floor(v * kSparseBlocksPerAxis)); };
    return cell(c.x) + 16 * cell(c.y) + 256 * cell(c.z);
}

Aabb block_box(std::uint32_t block) {
    const float h = 1.0f / kSparseBlocksPerAxis;
    const Vec3 lo(float(block % 16) * h, float(block / 16 % 16) * h, float(block / 256) * h);
    return {lo, lo + Vec3(h)};
}

/// The occupied blocks of the cluster triangles (all but the two corner ones, which are last).
std::set<std::uint32_t> occupied_blocks(const Scene& scene) {
    std::set<std::uint32_t> blocks;
    for (std::uint32_t i = 0; i < kSparseClusterTriangles; ++i) blocks.insert(block_of(scene.triangles[i]));
    return blocks;
}

TEST(SparseScene, HasTheSameTriangleCountAtEveryFill) {
    for (const std::string f : {"0.000001", "0.01", "0.03", "0.1", "0.25", "0.3", "0.77", "1", "1.0"}) {
        const Scene scene = load_scene("sparse:" + f);
        EXPECT_EQ(scene.triangle_count(), 65536u + 2u) << f;
        EXPECT_EQ(scene.sphere_count(), 0u) << f;
        EXPECT_EQ(scene.name, "sparse:" + f);
        for (std::uint32_t i = 0; i < scene.triangle_count(); ++i) ASSERT_EQ(scene.degenerate[i], 0) << f << " " << i;
    }
}

TEST(SparseScene, OccupiesRoundFTimes4096Blocks) {
    // round(F * 4096), counted by hand; at least one block however small F is.
    const std::vector<std::pair<std::string, std::size_t>> cases = {
        {"0.01", 41},  {"0.03", 123},  {"0.1", 410},     {"0.3", 1229},       {"1.0", 4096},
        {"0.5", 2048}, {"0.0001", 1},  {"0.000001", 1},  {"0.00037", 2},      {"0.999", 4092}};
    for (const auto& [f, blocks] : cases) {
        EXPECT_EQ(sparse_block_count(std::stod(f)), blocks) << f;
        EXPECT_EQ(occupied_blocks(load_scene("sparse:" + f)).size(), blocks) << f;
    }
}

TEST(SparseScene, SpreadsTheTrianglesEvenlyOverItsBlocks) {
    for (const std::string& f : kPlanFills) {
        const Scene scene = load_scene("sparse:" + f);
        std::vector<std::uint32_t> per_block(kSparseBlockCount, 0);
        for (std::uint32_t i = 0; i < kSparseClusterTriangles; ++i) ++per_block[block_of(scene.triangles[i])];
        std::uint32_t fewest = kSparseClusterTriangles, most = 0;
        for (std::uint32_t n : per_block)
            if (n > 0) fewest = std::min(fewest, n), most = std::max(most, n);
        EXPECT_LE(most - fewest, 1u) << f;
    }
}

TEST(SparseScene, EveryTriangleLiesInsideItsBlockAndTheUnitBox) {
    const Aabb unit{Vec3(0), Vec3(1)};
    for (const std::string& f : kPlanFills) {
        const Scene scene = load_scene("sparse:" + f);
        for (std::uint32_t i = 0; i < scene.triangle_count(); ++i) {
            const Triangle& t = scene.triangles[i];
            for (const Vec3& v : {t.a, t.b, t.c}) ASSERT_TRUE(unit.contains(v)) << f << " triangle " << i;
            if (i >= kSparseClusterTriangles) continue;  // the corner triangles
            const Aabb block = block_box(block_of(t));
            for (const Vec3& v : {t.a, t.b, t.c}) ASSERT_TRUE(block.contains(v)) << f << " triangle " << i;
        }
    }
}

TEST(SparseScene, ClusterTrianglesAreAThirdOfABlockAndRandomlyOriented) {
    const Scene scene = load_scene("sparse:0.1");
    const double third = 1.0 / (3.0 * kSparseBlocksPerAxis);
    double normal_sum[3] = {0, 0, 0};
    for (std::uint32_t i = 0; i < kSparseClusterTriangles; ++i) {
        const Triangle& t = scene.triangles[i];
        for (const float edge : {length(t.b - t.a), length(t.c - t.b), length(t.a - t.c)})
            ASSERT_NEAR(edge, third, 0.01 * third) << "triangle " << i;
        const Vec3 n = normalize(cross(t.b - t.a, t.c - t.a));
        for (int axis = 0; axis < 3; ++axis) normal_sum[axis] += std::fabs(n[axis]);
    }
    // Uniform normals have |n.x|, |n.y|, |n.z| uniform in [0, 1]: a mean of 1/2 on every axis.
    for (int axis = 0; axis < 3; ++axis) EXPECT_NEAR(normal_sum[axis] / kSparseClusterTriangles, 0.5, 0.01) << axis;
}

TEST(SparseScene, BoundsAreExactlyTheUnitBoxAtEveryFill) {
    for (const std::string f : {"0.000001", "0.01", "0.3", "1.0"}) {
        const Scene scene = load_scene("sparse:" + f);
        EXPECT_EQ(scene.bounds.lo, Vec3(0)) << f;
        EXPECT_EQ(scene.bounds.hi, Vec3(1)) << f;
    }
}

TEST(SparseScene, TwoLoadsAreBitIdentical) {
    const Scene a = load_scene("sparse:0.3"), b = load_scene("sparse:0.3");
    ASSERT_EQ(a.vertices.size(), b.vertices.size());
    EXPECT_EQ(std::memcmp(a.vertices.data(), b.vertices.data(), a.vertices.size() * sizeof(Vec3)), 0);
    EXPECT_EQ(a.indices, b.indices);
    EXPECT_EQ(a.hash, b.hash);
}

TEST(SparseScene, IsTheSameBitsAsWhenItWasWritten) {
    // Integer arithmetic only, so no compiler or platform may change these; a change of the
    // generator changes every recorded batch's scene hash and must be on purpose.
    for (const auto& [fill, hash] : {std::pair{0.01, 0x91146e02fa43e929ull}, std::pair{1.0, 0x4ced7d63abced142ull}}) {
        const Scene scene = make_sparse_scene(fill, kSparseSceneSeed);
        EXPECT_EQ(fnv1a64(scene.vertices.data(), scene.vertices.size() * sizeof(Vec3)), hash) << fill;
    }
}

TEST(SparseScene, DifferentFillsAndSeedsGiveDifferentScenes) {
    std::set<std::uint64_t> hashes;
    for (const std::string& f : kPlanFills) EXPECT_TRUE(hashes.insert(load_scene("sparse:" + f).hash).second) << f;
    Scene other_seed = make_sparse_scene(0.3, kSparseSceneSeed + 1);
    other_seed.finalize();
    EXPECT_FALSE(hashes.count(other_seed.hash));
}

TEST(SparseScene, TheBlocksOfASmallerFillAreAmongThoseOfALargerOne) {
    std::set<std::uint32_t> smaller;
    for (const std::string& f : kPlanFills) {
        const std::set<std::uint32_t> blocks = occupied_blocks(load_scene("sparse:" + f));
        for (std::uint32_t b : smaller) EXPECT_TRUE(blocks.count(b)) << f << " lacks block " << b;
        smaller = blocks;
    }
}

TEST(SparseScene, EveryViewSeesTheWholeBoxFromOutsideAndTheLightsAreOutside) {
    const Scene scene = load_scene("sparse:0.5");
    ASSERT_EQ(scene.views.size(), 3u);
    ASSERT_EQ(scene.lights.size(), 3u);
    for (const Camera& view : scene.views) {
        EXPECT_FALSE(scene.bounds.contains(view.eye));
        EXPECT_EQ(view.target, Vec3(0.5f));
        EXPECT_EQ(view.fov_y_deg, 45.0f);
        const Vec3 axis = normalize(view.target - view.eye);
        for (int corner = 0; corner < 8; ++corner) {
            const Vec3 p(float(corner & 1), float(corner >> 1 & 1), float(corner >> 2 & 1));
            // Within the half field of view of the axis: inside the square image.
            const float cos_angle = dot(normalize(p - view.eye), axis);
            EXPECT_GT(cos_angle, std::cos(22.5f * 3.14159265f / 180.0f)) << "corner " << corner;
        }
    }
    for (const Vec3& light : scene.lights) EXPECT_FALSE(scene.bounds.contains(light));
}

TEST(SparseScene, MakeRefusesAFillOutsideZeroToOne) {
    for (const double fill : {0.0, -0.25, 1.0000001, std::nan("")}) EXPECT_THROW(make_sparse_scene(fill, 1), std::invalid_argument);
}

TEST(SparseScene, RecordsWithTheCli) {
    TempDir dir("lsb_sparse");
    const CliResult r = lsbench("record --scene sparse:0.03 --out " + dir.file("rays") + " --res 16 --bounces 1 --view 2");
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_TRUE(std::filesystem::exists(dir / "rays" / "shadow.rays"));
}

}  // namespace
}  // namespace lsb
