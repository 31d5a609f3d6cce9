// linespace/ntree_packet_form.h and its lanes (linespace/ntree_packet_lanes.h): the lane
// operations (masks, horizontal min and max, slices clamped to the grid), and packet formation:
// a coherent group walks together along its major axis, an incoherent, a far or a too small one
// does not, and the packet's lanes mark the axes the walk treats as parallel. The lookup's shaft
// index in lanes (linespace/ntree_packet_lookup.h) is the scalar one. The walk that uses them:
// test_ntree_packet.cpp.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

#include "linespace/ntree_builder.h"
#include "linespace/ntree_packet_form.h"
#include "linespace/ntree_packet_lanes.h"
#include "linespace/ntree_packet_lookup.h"
#include "linespace/shaft.h"
#include "tests/support/test_scenes.h"

namespace lsb {
namespace {

using namespace lsb::testing;
using namespace lsb::ntree_packet;

TEST(NTreePacketLanes, MasksMinMaxAndSlicesLaneByLane) {
    for (Mask m : {0u, 0xffu, 0x5au, 0x81u}) EXPECT_EQ(lanes_of(vector_of(m)), m);
    const std::int32_t ints[W] = {5, -1, 7, 3, 3, 9, 0, 2};
    const VI v = load(ints);
    EXPECT_EQ(hmin(v), -1);
    EXPECT_EQ(hmax(v), 9);
    EXPECT_EQ(lanes_of(v > 4), 0x25u);
    EXPECT_EQ(hmin(vmax(v, VI{} + 3)), 3);
    EXPECT_EQ(hmax(vmin(v, VI{} + 3)), 3);
    std::vector<int> order;
    for_lanes(0x91u, [&](int l) { order.push_back(l); });
    EXPECT_EQ(order, (std::vector<int>{0, 4, 7}));
    const float t[W] = {-1.0f, 0.0f, 0.49f, 0.5f, 1.99f, 2.0f, 3.9f, 100.0f};
    const VI slice = slices_of(VF{}, VF{} + 1.0f, load(t), 0.0f, 2.0f, 4);  // cells of 0.5 in [0, 2)
    const std::int32_t want[W] = {0, 0, 0, 1, 3, 3, 3, 3};
    for (int l = 0; l < W; ++l) EXPECT_EQ(slice[l], want[l]) << "lane " << l << ": clamped to [0, n - 1]";
    const VF x[3] = {load(t), VF{} - 5.0f, VF{}};
    EXPECT_EQ(max_abs(x)[0], 5.0f);
    EXPECT_EQ(max_abs(x)[7], 100.0f);
    EXPECT_EQ(vabs(VF{} - 2.0f)[3], 2.0f);
    EXPECT_EQ(vmin(load(t), VF{})[7], 0.0f);
    EXPECT_EQ(vmax(load(t), VF{})[0], 0.0f);
}

struct Group {
    Scene scene = finalized(triangle_soup(3, 200, 0.1f), "soup");
    NTree tree = build_ntree(scene, NTreeBuildConfig{});
    /// Which rays of `rays` walk together, and along which axis and sign.
    Choice choose(const std::vector<Ray>& rays) const {
        Choice c;
        c.lanes = choose_lanes(scene, tree, transpose(rays.data(), int(rays.size())), int(rays.size()), c.major, c.sign);
        return c;
    }
};

/// `count` rays from near `org` along `dir`, slightly spread.
std::vector<Ray> beam(Vec3 org, Vec3 dir, int count) {
    std::vector<Ray> rays;
    for (int i = 0; i < count; ++i) rays.push_back({org + Vec3(0.01f * float(i), 0.0f, 0.0f), 0.0f, dir + Vec3(0, 0.01f * float(i), 0)});
    return rays;
}

TEST(NTreePacketForm, ACoherentGroupWalksTogetherAlongItsMajorAxis) {
    const Group g;
    const Choice down = g.choose(beam(Vec3(0, 0, 3), Vec3(0.1f, 0.2f, -1), 8));
    EXPECT_EQ(down.lanes, 0xffu);
    EXPECT_EQ(down.major, 2);
    EXPECT_EQ(down.sign, -1);
    const Choice short_group = g.choose(beam(Vec3(-3, 0, 0), Vec3(1, 0.1f, 0), 5));
    EXPECT_EQ(short_group.lanes, 0x1fu) << "a group of 5 (the end of a chunk)";
    EXPECT_EQ(short_group.major, 0);
    EXPECT_EQ(short_group.sign, 1);
    EXPECT_EQ(g.choose(beam(Vec3(0, 0, 3), Vec3(0, 0, -1), kPacketMinRays - 1)).lanes, 0u) << "too few rays";
}

TEST(NTreePacketForm, AnIncoherentOrFarGroupDoesNot) {
    const Group g;
    std::vector<Ray> scattered;
    const Vec3 dirs[8] = {Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0),
                          Vec3(0, 0, 1), Vec3(0, 0, -1), Vec3(1, 1, 1), Vec3(-1, -1, 1)};
    for (const Vec3& d : dirs) scattered.push_back({Vec3(0), 0.0f, d});
    EXPECT_EQ(g.choose(scattered).lanes, 0u);
    EXPECT_EQ(g.choose(beam(Vec3(0, 0, 1e7f), Vec3(0, 0, -1), 8)).lanes, 0u) << "far origins walk alone";
    std::vector<Ray> mixed = beam(Vec3(0, 0, 3), Vec3(0, 0, -1), 8);
    mixed[2].dir = Vec3(0, 0, 1), mixed[5].dir = Vec3(1, 0, 0);  // two point elsewhere
    EXPECT_EQ(g.choose(mixed).lanes, 0xdbu) << "the others still walk together";
}

TEST(NTreePacketForm, TheLanesMarkParallelAxesAndKeepTheRaysOwnDirection) {
    const Group g;
    std::vector<Ray> rays = beam(Vec3(0, 0, 3), Vec3(0, 0.01f, -1), 6);
    rays[0].dir = Vec3(0, 0, -1);  // parallel to x and y
    const Choice c = g.choose(rays);
    ASSERT_EQ(c.lanes, 0x3fu);
    PacketRays p;
    fill_packet(g.tree, transpose(rays.data(), 6), c.lanes, p);
    EXPECT_EQ(p.parallel[0][0], -1);
    EXPECT_EQ(p.parallel[1][0], -1);
    EXPECT_EQ(p.parallel[2][0], 0);
    EXPECT_EQ(p.step[2][0], -1);
    EXPECT_EQ(p.step[0][0], 0);
    EXPECT_EQ(p.dir[1][0], 0.0f);
    EXPECT_EQ(p.parallel[1][1], 0) << "a y of 0.01 is walked";
    EXPECT_EQ(p.step[1][1], 1);
    EXPECT_EQ(p.line_dir[1][1], rays[1].dir.y);
    EXPECT_EQ(p.org[0][5], rays[5].org.x);
    EXPECT_EQ(p.org[0][7], p.org[0][0]) << "a lane past the group copies a walked one";
    EXPECT_EQ(p.tfar[6], p.tfar[0]);
}


TEST(NTreePacketLookup, ShaftsInLanesAreTheScalarShafts) {
    std::mt19937 rng(3);
    for (int n : {2, 5, 8}) {
        for (int round = 0; round < 200; ++round) {
            std::int32_t fa[W], fb[W], la[W], lb[W];
            for (int l = 0; l < W; ++l) {
                fa[l] = int(rng() % 6), fb[l] = int((fa[l] + 1 + rng() % 5) % 6);  // two different faces
                la[l] = int(rng() % std::uint32_t(n * n)), lb[l] = int(rng() % std::uint32_t(n * n));
            }
            const VI lanes = shafts_of_faces(n, load(fa), load(la), load(fb), load(lb));
            for (int l = 0; l < W; ++l)
                ASSERT_EQ(std::uint32_t(lanes[l]), shaft_of_faces(n, fa[l], std::uint32_t(la[l]), fb[l], std::uint32_t(lb[l])))
                    << "N=" << n << " faces " << fa[l] << " " << fb[l];
        }
    }
}

}  // namespace
}  // namespace lsb
