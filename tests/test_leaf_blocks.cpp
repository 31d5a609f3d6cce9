// The leaves' SoA blocks (core/leaf_blocks.h) and the block pre-test (core/candidate_filter.h):
// the placement rule, the rows copied from the scene, and a pre-test that never drops a
// primitive the scalar shared test hits, whatever the leaf's range within its blocks.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cstring>
#include <random>
#include <vector>

#include "core/candidate_filter.h"
#include "core/leaf_blocks.h"
#include "core/primitive.h"
#include "tests/support/test_scenes.h"

using namespace lsb;

namespace {

/// Triangles and spheres in one id space, and leaves of every size from 0 to 20 appended with
/// the placement rule.
struct BlockFixture {
    Scene scene;
    std::vector<std::uint32_t> ids;
    std::vector<std::pair<std::uint64_t, std::uint64_t>> leaves;  // (first, count)
    LeafBlocks blocks;

    BlockFixture() {
        scene = lsb::testing::triangle_soup(5, 300, 0.3f);
        lsb::testing::append(scene, lsb::testing::random_spheres(6, 100, 0.1f));
        scene = lsb::testing::finalized(scene, "soup and spheres");
        std::vector<std::uint32_t> usable;  // degenerate triangles are never binned
        for (std::uint32_t p = 0; p < scene.prim_count(); ++p)
            if (scene.is_sphere(p) || !scene.degenerate[p]) usable.push_back(p);
        std::mt19937 rng(7);
        std::uniform_int_distribution<std::size_t> pick(0, usable.size() - 1);
        for (int round = 0; round < 6; ++round)
            for (std::uint64_t count = 0; count <= 20; ++count) {
                std::vector<std::uint32_t> leaf(count);
                for (auto& id : leaf) id = usable[pick(rng)];
                leaves.emplace_back(append_leaf(ids, leaf.data(), leaf.data() + count), count);
            }
        pad_to_blocks(ids);
        blocks = LeafBlocks(scene, ids);
    }
};

}  // namespace

TEST(LeafBlocks, SmallLeavesStayInOneBlockAndLongOnesStartAtOne) {
    EXPECT_EQ(leaf_start(0, 8), 0u);
    EXPECT_EQ(leaf_start(3, 5), 3u);   // 3..7: fits
    EXPECT_EQ(leaf_start(3, 6), 8u);   // would cross
    EXPECT_EQ(leaf_start(5, 9), 8u);   // long: at a block
    EXPECT_EQ(leaf_start(16, 9), 16u);
    EXPECT_EQ(leaf_start(7, 0), 7u);   // an empty leaf takes no room
    const BlockFixture f;
    EXPECT_EQ(f.ids.size() % kBlockLanes, 0u);
    for (const auto& [first, count] : f.leaves) {
        if (count == 0) continue;
        if (count <= kBlockLanes) EXPECT_EQ(first / kBlockLanes, (first + count - 1) / kBlockLanes) << first;
        else EXPECT_EQ(first % kBlockLanes, 0u) << first;
    }
}

TEST(LeafBlocks, RowsHoldTheSceneDataOfEverySlot) {
    const BlockFixture f;
    for (std::size_t slot = 0; slot < f.ids.size(); ++slot) {
        const PrimBlock& b = f.blocks.data()[slot / kBlockLanes];
        const std::size_t lane = slot % kBlockLanes;
        const std::uint32_t id = f.ids[slot];
        EXPECT_EQ(b.id[lane], id);
        if (id == kNoHit) {
            for (int r = 0; r < 9; ++r) EXPECT_EQ(b.row[r][lane], 0.0f);
        } else if (id < f.scene.triangle_count()) {
            const Triangle& t = f.scene.triangles[id];
            EXPECT_EQ(b.row[0][lane], t.a.x);
            EXPECT_EQ(b.row[4][lane], t.b.y);
            EXPECT_EQ(b.row[8][lane], t.c.z);
        } else {
            const Sphere& s = f.scene.sphere(id);
            EXPECT_EQ(b.row[2][lane], s.center.z);
            EXPECT_EQ(b.row[3][lane], s.radius);
        }
    }
}

// An update's way to keep the blocks: slots rewritten one by one, ids appended and then
// followed, and a rewrite followed in the blocks' own memory; each time the same bytes as
// blocks made afresh from the ids.
TEST(LeafBlocks, FollowingTheIdsGivesTheBlocksOfAFreshCopy) {
    BlockFixture f;
    auto expect_fresh = [&](const char* what) {
        const LeafBlocks fresh(f.scene, f.ids);
        ASSERT_EQ(f.blocks.slots(), f.ids.size()) << what;
        EXPECT_EQ(std::memcmp(f.blocks.data(), fresh.data(), f.ids.size() / kBlockLanes * sizeof(PrimBlock)), 0) << what;
    };
    f.ids[3] = f.ids[20], f.ids[41] = kNoHit;
    f.blocks.assign(f.scene, 3, f.ids[3]), f.blocks.assign(f.scene, 41, kNoHit);
    expect_fresh("slots assigned");
    const std::uint64_t before = f.blocks.slots();
    const std::vector<std::uint32_t> leaf(f.ids.begin() + 8, f.ids.begin() + 27);
    append_leaf(f.ids, leaf.data(), leaf.data() + leaf.size());
    pad_to_blocks(f.ids);
    f.blocks.follow(f.scene, f.ids, before);
    expect_fresh("a leaf appended");
    f.ids.resize(f.ids.size() / 2 / kBlockLanes * kBlockLanes);
    std::reverse(f.ids.begin(), f.ids.end());
    f.blocks.follow(f.scene, f.ids, 0);
    expect_fresh("rewritten, shorter");
}

TEST(LeafBlocks, PreTestKeepsEveryHitOfTheLeafRangeAndNothingOutsideIt) {
    const BlockFixture f;
    const LeafData leaf{f.blocks.data()};
    int hits = 0;
    for (const Ray& r : lsb::testing::random_rays(8, 400)) {
        const PreparedRay pr(r);
        const CandidateFilter filter(f.scene, pr);
        for (const auto& [first, count] : f.leaves) {
            std::vector<std::uint32_t> tested;
            first_possible_hit(filter, leaf, first, count, [&](const PrimBlock& b, std::uint32_t lane) {
                tested.push_back(b.id[lane]);
                float t0, t1;  // the block's copy gives the scene's answer
                EXPECT_EQ(intersect_block_lane(f.scene, b, lane, pr, r.tnear, r.tfar, t0),
                          intersect_primitive(f.scene, b.id[lane], pr, r.tnear, r.tfar, t1));
                return false;
            });
            std::vector<std::uint32_t> in_range(f.ids.begin() + std::ptrdiff_t(first),
                                                f.ids.begin() + std::ptrdiff_t(first + count));
            for (std::uint32_t prim : tested) EXPECT_NE(std::find(in_range.begin(), in_range.end(), prim), in_range.end());
            for (std::uint32_t prim : in_range) {
                float t;
                if (!intersect_primitive(f.scene, prim, pr, r.tnear, r.tfar, t)) continue;
                ++hits;
                EXPECT_NE(std::find(tested.begin(), tested.end(), prim), tested.end())
                    << "the pre-test dropped primitive " << prim << ", which the ray hits";
            }
        }
    }
    EXPECT_GT(hits, 100);  // the rays do hit the leaves
}

// A build without AVX2 runs PortableFilter: it must keep exactly the AVX2 lanes, so that the
// counts of a leaf stage do not depend on the ISA. Random rays, and rays along an axis through
// a vertex of the block (edge functions exactly 0, the double re-evaluation's case) or through
// a sphere's centre.
TEST(LeafBlocks, PortablePreTestKeepsTheLanesOfTheAvx2One) {
    const BlockFixture f;
    std::vector<Ray> rays = lsb::testing::random_rays(9, 300);
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> coord(-2.0f, 2.0f);
    for (std::uint64_t b = 0; b < f.blocks.slots() / kBlockLanes; b += 3) {
        const PrimBlock& block = f.blocks.data()[b];
        for (std::uint32_t lane = 0; lane < kBlockLanes; lane += 3) {
            if (block.id[lane] == kNoHit) continue;
            const Vec3 target{block.row[0][lane], block.row[1][lane], block.row[2][lane]};  // a vertex, or a centre
            const int axis = int((lane + b) % 3);
            Ray r;
            r.dir = {0.0f, 0.0f, 0.0f};
            r.dir[std::size_t(axis)] = coord(rng) < 0.0f ? -1.0f : 1.0f;
            r.org = target - r.dir * 3.0f;  // the other two coordinates are the target's, exactly
            rays.push_back(r);
        }
    }
    int kept = 0, dropped = 0;
    for (const Ray& r : rays) {
        const PreparedRay pr(r);
        const CandidateFilter simd(f.scene, pr);
        const PortableFilter portable(f.scene, pr);
        for (std::uint64_t b = 0; b < f.blocks.slots() / kBlockLanes; ++b) {
            const PrimBlock& block = f.blocks.data()[b];
            for (std::uint32_t lanes : {0xffu, 0x0fu, 0xf0u, 0x5au}) {
                const std::uint32_t keep = simd.maybe_hit(block, lanes);
                ASSERT_EQ(portable.maybe_hit(block, lanes), keep) << "block " << b << ", lanes " << lanes;
                kept += std::popcount(keep), dropped += std::popcount(lanes) - std::popcount(keep);
            }
        }
    }
    EXPECT_GT(kept, 1000);     // both sides of the test are met
    EXPECT_GT(dropped, 10000);
}

// The boundaries in exact arithmetic: integer triangles and unit spheres met by rays along the
// axes from integer origins, so that an edge function is exactly 0 beside two of mixed signs
// (kept: the double re-evaluation decides) and a discriminant exactly 0 (a tangent: kept).
TEST(LeafBlocks, PortablePreTestKeepsTheAvx2LanesOnExactZeros) {
    const BlockFixture f;
    PrimBlock tris{}, spheres{};
    const float t[8][9] = {{0, 0, 0, 2, 0, 0, 0, 2, 0}, {0, 0, 1, 2, 0, 1, 2, 2, 1}, {1, 0, 0, 1, 2, 0, 1, 0, 2},
                           {0, 1, 0, 2, 1, 0, 0, 1, 2}, {-1, -1, 0, 3, -1, 0, -1, 3, 0}, {0, 0, -1, 1, 1, -1, 2, 0, -1},
                           {2, 0, 0, 0, 2, 0, 0, 0, 2}, {1, 1, 0, 1, 1, 2, 1, 3, 0}};
    for (std::uint32_t lane = 0; lane < kBlockLanes; ++lane) {
        tris.id[lane] = lane;  // ids below triangle_count: triangles
        spheres.id[lane] = f.scene.triangle_count() + lane;
        for (int k = 0; k < 9; ++k) tris.row[k][lane] = t[lane][k];
        const float centre[4] = {float(lane % 3), float(lane / 3), float(lane % 2), 1.0f};
        for (int k = 0; k < 4; ++k) spheres.row[k][lane] = centre[k];
    }
    int zeros_kept = 0;
    for (int axis = 0; axis < 3; ++axis)
        for (float sign : {-1.0f, 1.0f})
            for (int i = -1; i <= 3; ++i)
                for (int j = -1; j <= 3; ++j) {
                    Ray r;
                    r.dir = {0.0f, 0.0f, 0.0f};
                    r.dir[std::size_t(axis)] = sign;
                    r.org = {float(i), float(j), float(i + j)};
                    r.org[std::size_t(axis)] = -5.0f * sign;
                    const PreparedRay pr(r);
                    const CandidateFilter simd(f.scene, pr);
                    const PortableFilter portable(f.scene, pr);
                    for (const PrimBlock* block : {&tris, &spheres}) {
                        const std::uint32_t keep = simd.maybe_hit(*block, 0xffu);
                        ASSERT_EQ(portable.maybe_hit(*block, 0xffu), keep) << "axis " << axis << " at " << i << ", " << j;
                        zeros_kept += std::popcount(keep);
                    }
                }
    EXPECT_GT(zeros_kept, 100);
}
