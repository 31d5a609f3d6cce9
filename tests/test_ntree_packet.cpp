// Packet traversal (packet=8, and tiles of 64 at packet=64; linespace/ntree_packet.h): on
// coherent packets (camera rays in rows and in tiles, rays to a point light, parallel beams
// along and off the axes, rays starting inside and cut short) and on incoherent ones, every
// answer is bit for bit the single-ray walk's and the brute force's; the counters show the
// packets were really walked together (or the rays alone); the keys go only where they are
// supported. The walk (linespace/ntree_packet_walk.h), the tile walk
// (linespace/ntree_tile_walk.h) and the line-space lookup per ray and per packet
// (linespace/ntree_packet_lookup.h) are tested here through the structure; packet formation
// and the lanes in test_ntree_packet_form.cpp. Adversarial rays are the conformance suite's
// (test_conformance.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "baselines/bruteforce_accel.h"
#include "core/error.h"
#include "harness/registry.h"
#include "linespace/ntree_packet.h"
#include "tests/support/bit_exact.h"
#include "tests/support/test_scenes.h"

namespace lsb {
namespace {

using namespace lsb::testing;

/// A pinhole camera's rays over the scene, row by row (the recorded order of primary rays).
std::vector<Ray> camera_rays(const Scene& scene, Vec3 eye, int res) {
    const Vec3 centre = scene.bounds.center();
    const Vec3 forward = normalize(centre - eye);
    const Vec3 right = normalize(cross(forward, std::fabs(forward.y) < 0.9f ? Vec3(0, 1, 0) : Vec3(1, 0, 0)));
    const Vec3 up = cross(right, forward);
    std::vector<Ray> rays;
    for (int y = 0; y < res; ++y)
        for (int x = 0; x < res; ++x) {
            const float u = (float(x) + 0.5f) / float(res) - 0.5f, v = (float(y) + 0.5f) / float(res) - 0.5f;
            Ray r;
            r.org = eye;
            r.dir = forward + right * (0.8f * u) + up * (0.8f * v);
            rays.push_back(r);
        }
    return rays;
}

/// Row-major rays of a res x res image in 8 x 8 tiles, row-major inside a tile (res a
/// multiple of 8): 64 consecutive rays are one tile, as --order tile8 gives packet=64.
std::vector<Ray> in_tiles(const std::vector<Ray>& rays, int res) {
    std::vector<Ray> out;
    for (int ty = 0; ty < res; ty += 8)
        for (int tx = 0; tx < res; tx += 8)
            for (int y = ty; y < ty + 8; ++y)
                for (int x = tx; x < tx + 8; ++x) out.push_back(rays[std::size_t(y * res + x)]);
    return out;
}

/// Segments from points near the surface toward a point light: any-hit's coherent batch.
std::vector<Ray> rays_to_light(const std::vector<Ray>& primary, const Answers& hits, Vec3 light) {
    std::vector<Ray> rays;
    for (std::size_t i = 0; i < primary.size(); ++i) {
        if (!hits.hits[i].found()) continue;
        Ray r;
        r.org = primary[i].org + primary[i].dir * (hits.hits[i].t * 0.999f);
        r.dir = light - r.org;
        r.tnear = 1e-4f;
        r.tfar = 1.0f;
        rays.push_back(r);
    }
    return rays;
}

/// A beam: a grid of origins on a plane across `dir`, every ray with that direction.
std::vector<Ray> beam(Vec3 dir, Vec3 origin, Vec3 du, Vec3 dv, int side, float tnear = 0.0f, float tfar = 1e30f) {
    std::vector<Ray> rays;
    for (int j = 0; j < side; ++j)
        for (int i = 0; i < side; ++i) {
            Ray r;
            r.org = origin + du * float(i) + dv * float(j);
            r.dir = dir;
            r.tnear = tnear;
            r.tfar = tfar;
            rays.push_back(r);
        }
    return rays;
}

struct Batch {
    std::string name;
    std::vector<Ray> rays;
};

std::vector<Batch> coherent_batches(const Scene& scene) {
    const Vec3 c = scene.bounds.center();
    const float r = scene.bounds.diagonal();
    std::vector<Batch> out;
    out.push_back({"camera", camera_rays(scene, c + Vec3(0.3f, 0.4f, 1.2f) * r, 48)});
    out.push_back({"camera in tiles", in_tiles(camera_rays(scene, c + Vec3(-0.4f, 0.3f, 1.1f) * r, 48), 48)});
    out.push_back({"camera down an axis", camera_rays(scene, c + Vec3(0.0f, 0.0f, -1.5f) * r, 32)});
    out.push_back({"camera inside", camera_rays(scene, c + Vec3(0.05f, -0.02f, 0.03f) * r, 32)});
    const float step = r / 200.0f;
    const Vec3 corner = scene.bounds.lo - Vec3(r * 0.1f);
    out.push_back({"beam along x", beam(Vec3(1, 0, 0), corner, Vec3(0, step, 0), Vec3(0, 0, step), 48)});
    out.push_back({"beam along -y, cut short",
                   beam(Vec3(0, -1, 0), scene.bounds.hi + Vec3(r * 0.1f), Vec3(-step, 0, 0), Vec3(0, 0, -step), 48,
                        0.3f * r, 0.9f * r)});
    out.push_back({"beam off the axes",
                   beam(Vec3(0.7f, 0.2f, -0.3f), corner + Vec3(0, 0, r), Vec3(0, step, 0), Vec3(step, 0, step), 48)});
    // Every other ray tilted off x: packets whose lanes mix parallel axes and none.
    std::vector<Ray> mixed = beam(Vec3(1, 0, 0), corner, Vec3(0, step, 0), Vec3(0, 0, step), 32);
    for (std::size_t i = 1; i < mixed.size(); i += 2) mixed[i].dir = Vec3(1.0f, 0.01f, -0.02f);
    out.push_back({"beam along x, every other ray tilted", std::move(mixed)});
    out.push_back({"beam on split planes",
                   beam(Vec3(0, 0, 1), Vec3(c.x, c.y, scene.bounds.lo.z - r * 0.1f), Vec3(step * 0.5f, 0, 0),
                        Vec3(0, step * 0.5f, 0), 32)});
    return out;
}

const char* const kPacketSpecs[] = {
    "ntree:N=8,d=3,packet=8",         "ntree:N=4,d=4,leaf=2,packet=8",  "ntree:N=3,d=3,leaf=2,dense=1,packet=8",
    "linespace:N=6,d=3,packet=8",     "linespace:N=5,d=3,share=10,packet=8", "linespace:N=6,d=5,auto=1,packet=8",
    "ntree:N=12,d=6,auto=1,packet=8", "linespace:N=6,d=3,packet=8,lookup=packet",
    "linespace:N=5,d=4,leaf=2,share=10,packet=8,lookup=packet",
    // Tiles of 64 (ntree_tile_walk.h): the frustum walk, its fallback to packets, both lookups.
    "ntree:N=8,d=3,packet=64",        "ntree:N=4,d=4,leaf=2,packet=64", "ntree:N=3,d=3,leaf=2,dense=1,packet=64",
    "linespace:N=6,d=3,packet=64",    "ntree:N=12,d=6,auto=1,packet=64", "linespace:N=6,d=3,packet=64,lookup=packet",
    "linespace:N=5,d=4,leaf=2,share=10,packet=64,lookup=packet", "linespace:N=6,d=3,packet=64,lookup=tile",
    "linespace:N=5,d=4,leaf=2,dense=1,packet=64,lookup=tile",  "linespace:N=9,d=2,packet=64,lookup=tile",
};

std::string without_packet(std::string spec) {
    const auto at = spec.find(",packet=");
    spec.erase(at, spec.find_first_not_of("0123456789", at + 8) - at);
    for (const char* lookup : {",lookup=packet", ",lookup=tile"})
        if (const auto at_lookup = spec.find(lookup); at_lookup != std::string::npos)
            spec.erase(at_lookup, std::string(lookup).size());
    return spec;
}

/// On every coherent batch, packets answer bit for bit as the single-ray walk and the brute
/// force do, and most rays are walked in packets.
void expect_packets_exact(const Scene& scene, const std::string& what) {
    const std::vector<Batch> batches = coherent_batches(scene);
    const auto brute = make_bruteforce_accel();
    brute->build(scene, {});
    for (const char* spec : kPacketSpecs) {
        const auto packet = make_accel(parse_accel_spec(spec));
        const auto single = make_accel(parse_accel_spec(without_packet(spec)));
        packet->build(scene, {});
        single->build(scene, {});
        std::uint64_t hits = 0;
        for (const Batch& b : batches) {
            const std::string label = what + " " + spec + " " + b.name;
            TraceCounters counters;
            const Answers got = trace_answers(*packet, b.rays, &counters);
            EXPECT_EQ(expect_bit_exact(trace_answers(*single, b.rays), got, b.rays, label + " vs single-ray"), 0);
            EXPECT_EQ(expect_bit_exact(trace_answers(*brute, b.rays), got, b.rays, label + " vs brute force"), 0);
            EXPECT_EQ(expect_bit_exact(got, trace_answers(*packet, b.rays), b.rays, label + " counted"), 0);
            // Every ray is answered once per query (closest and any hit), in a packet or alone.
            EXPECT_EQ(counters.packet_rays + counters.alone_rays, 2 * b.rays.size()) << label;
            EXPECT_GT(counters.packet_rays, b.rays.size()) << label << ": most rays should walk in packets";
            hits += std::uint64_t(hit_count(got));
        }
        EXPECT_GT(hits, 0u) << what << " " << spec;
        // Rays to a light from the camera's hits: the shadow batch.
        const std::vector<Ray>& cam = batches[0].rays;
        const std::vector<Ray> shadow = rays_to_light(cam, trace_answers(*brute, cam), scene.bounds.hi * 2.0f);
        ASSERT_FALSE(shadow.empty());
        EXPECT_EQ(expect_bit_exact(trace_answers(*brute, shadow), trace_answers(*packet, shadow), shadow,
                                   what + " " + spec + " shadow"),
                  0);
    }
}

TEST(NTreePacket, TrianglesAnswerAsTheSingleRayWalk) {
    expect_packets_exact(triangle_soup(7, 3000, 0.15f), "soup");
    expect_packets_exact(subdivided_cube(6, Vec3(-1.0f), Vec3(1.0f)), "cube");
}

TEST(NTreePacket, SpheresAndMixedScenesAnswerAsTheSingleRayWalk) {
    expect_packets_exact(random_spheres(3, 800, 0.08f), "spheres");
    expect_packets_exact(mixed_scene(11), "mixed");
}

TEST(NTreePacket, IncoherentRaysAreAnsweredAloneAndExactly) {
    const Scene scene = mixed_scene(5);
    const std::vector<Ray> rays = random_rays(9, 4000);
    for (const char* spec : kPacketSpecs) {
        const auto packet = make_accel(parse_accel_spec(spec));
        packet->build(scene, {});
        TraceCounters counters;
        const Answers got = trace_answers(*packet, rays, &counters);
        const auto brute = make_bruteforce_accel();
        brute->build(scene, {});
        EXPECT_EQ(expect_bit_exact(trace_answers(*brute, rays), got, rays, spec), 0);
        EXPECT_EQ(counters.packet_rays + counters.alone_rays, 2 * rays.size()) << spec;
        EXPECT_GT(counters.alone_rays, counters.packet_rays) << spec << ": random rays should walk alone";
    }
}

TEST(NTreePacket, LineSpacePacketsCountTheirLookups) {
    const Scene scene = random_spheres(3, 300, 0.02f);  // small spheres with empty space between
    const auto accel = make_accel(parse_accel_spec("linespace:N=6,d=3,leaf=2,packet=8"));
    accel->build(scene, {});
    const std::vector<Ray> rays = camera_rays(scene, scene.bounds.center() + Vec3(0.2f, 0.3f, 1.5f) * scene.bounds.diagonal(), 48);
    TraceCounters c;
    trace_answers(*accel, rays, &c);
    EXPECT_GT(c.ls_lookups, 0u);
    EXPECT_GT(c.ls_skips, 0u);
    EXPECT_LE(c.ls_skips, c.ls_lookups);
    EXPECT_GT(c.shaft_groups, 0u);
    EXPECT_LE(c.shared_shafts, c.shaft_groups);
}

/// lookup=packet computes the same shafts in lanes as lookup=ray does ray by ray, and
/// lookup=tile skips a node for a tile only where each ray's own lookup would: the same skips,
/// cells and primitive tests as lookup=ray, fewer lookups where the rays asking share a shaft
/// or a tile's rectangle of shafts is empty.
void expect_same_skips(const std::string& per_ray_spec, const std::string& other_spec, const Scene& scene,
                       TraceCounters& ray_sum, TraceCounters& other_sum) {
    const auto per_ray = make_accel(parse_accel_spec(per_ray_spec));
    const auto other = make_accel(parse_accel_spec(other_spec));
    per_ray->build(scene, {});
    other->build(scene, {});
    for (const Batch& b : coherent_batches(scene)) {
        const std::string label = other_spec + " " + b.name;
        TraceCounters r, p;
        const Answers a = trace_answers(*per_ray, b.rays, &r);
        EXPECT_EQ(expect_bit_exact(a, trace_answers(*other, b.rays, &p), b.rays, label), 0);
        EXPECT_EQ(p.ls_skips, r.ls_skips) << label;
        EXPECT_EQ(p.node_visits, r.node_visits) << label;
        EXPECT_EQ(p.prim_tests, r.prim_tests) << label;
        ray_sum += r, other_sum += p;
    }
}

TEST(NTreePacket, PacketLookupsMakeTheSameSkipsWithFewerLookups) {
    for (const Scene& scene : {random_spheres(3, 300, 0.02f), triangle_soup(4, 600, 0.05f)}) {
        TraceCounters r, p;
        expect_same_skips("linespace:N=6,d=3,leaf=2,packet=8", "linespace:N=6,d=3,leaf=2,packet=8,lookup=packet", scene,
                          r, p);
        EXPECT_GT(r.ls_skips, 0u);
        EXPECT_EQ(p.shaft_groups, r.shaft_groups);
        EXPECT_EQ(p.shared_shafts, r.shared_shafts);
        ASSERT_GT(r.shared_shafts, 0u);
        EXPECT_LT(p.ls_lookups, r.ls_lookups);
    }
}

/// lookup=tile skips a node for a tile only where each of its rays' own lookups would: the
/// same skips, cells and primitive tests as lookup=ray; on small spheres seen from afar, whole
/// tiles skip nodes (tile_skips) and the tile makes fewer lookups.
TEST(NTreePacket, TileLookupsMakeTheSameSkipsAsTheRays) {
    TraceCounters r, t;
    expect_same_skips("linespace:N=6,d=3,leaf=2,packet=64", "linespace:N=6,d=3,leaf=2,packet=64,lookup=tile",
                      random_spheres(3, 300, 0.02f), r, t);
    expect_same_skips("linespace:N=9,d=2,packet=64", "linespace:N=9,d=2,packet=64,lookup=tile",
                      random_spheres(5, 60, 0.03f), r, t);
    expect_same_skips("linespace:N=5,d=4,leaf=2,dense=1,packet=64",
                      "linespace:N=5,d=4,leaf=2,dense=1,packet=64,lookup=tile", triangle_soup(4, 600, 0.05f), r, t);
    EXPECT_EQ(r.tile_tests, 0u);
    EXPECT_GT(r.ls_skips, 0u);
    ASSERT_GT(t.tile_tests, 0u);
    EXPECT_GT(t.tile_skips, 0u);
    EXPECT_LE(t.tile_skips, t.tile_tests);
    EXPECT_LT(t.ls_lookups, r.ls_lookups);
}

TEST(NTreePacket, KeysGoWhereTheyAreSupported) {
    EXPECT_EQ(make_accel(parse_accel_spec("ntree:N=8,d=3,packet=8"))->spec(), "ntree:N=8,d=3,packet=8");
    EXPECT_EQ(make_accel(parse_accel_spec("linespace:N=6,d=3,auto=1,packet=8"))->spec(),
              "linespace:N=6,d=3,auto=1,packet=8");
    EXPECT_EQ(make_accel(parse_accel_spec("ntree:N=8,d=3,packet=0"))->spec(), "ntree:N=8,d=3");
    EXPECT_EQ(make_accel(parse_accel_spec("linespace:N=6,d=3,packet=8,lookup=packet"))->spec(),
              "linespace:N=6,d=3,packet=8,lookup=packet");
    EXPECT_EQ(make_accel(parse_accel_spec("linespace:N=6,d=3,packet=8,lookup=ray"))->spec(), "linespace:N=6,d=3,packet=8");
    EXPECT_EQ(make_accel(parse_accel_spec("linespace:N=6,d=3,packet=64,lookup=packet"))->spec(),
              "linespace:N=6,d=3,packet=64,lookup=packet");
    for (const char* bad : {"ntree:packet=4", "ntree:packet=7", "ntree:packet=16", "ntree:packet=63",
                            "ntree:expand=1,packet=8", "ntree:expand=1,packet=64", "linespace:approx=2,packet=64",
                            "linespace:mode=table,packet=8", "linespace:approx=2,packet=8",
                            "linespace:lookup=packet", "linespace:packet=8,lookup=tile", "linespace:lookup=tile"})
        EXPECT_THROW(make_accel(parse_accel_spec(bad)), InputError) << bad;
    const auto accel = make_accel(parse_accel_spec("ntree:N=8,d=3,packet=8"));
    accel->build(mixed_scene(2), {});
    EXPECT_NE(accel->settings().find("packet_width=8"), std::string::npos) << accel->settings();
    EXPECT_FALSE(accel->counter_support().parts);
    const auto tiles = make_accel(parse_accel_spec("ntree:N=8,d=3,packet=64"));
    tiles->build(mixed_scene(2), {});
    EXPECT_NE(tiles->settings().find("packet_width=64"), std::string::npos) << tiles->settings();
}

/// packet=64 on camera rays in tiles: one walk for many more rays than a packet of 8, fewer
/// cells visited per ray; with the rays in scanline order 64 rays are two rows, still a tile.
TEST(NTreePacket, TilesWalkAsOneFrustum) {
    const Scene scene = triangle_soup(7, 3000, 0.15f);
    const std::vector<Ray> rays =
        in_tiles(camera_rays(scene, scene.bounds.center() + Vec3(0.3f, 0.4f, 1.2f) * scene.bounds.diagonal(), 64), 64);
    TraceCounters c8, c64;
    const auto packet = make_accel(parse_accel_spec("ntree:N=8,d=3,packet=8"));
    const auto tile = make_accel(parse_accel_spec("ntree:N=8,d=3,packet=64"));
    packet->build(scene, {});
    tile->build(scene, {});
    EXPECT_EQ(expect_bit_exact(trace_answers(*packet, rays, &c8), trace_answers(*tile, rays, &c64), rays, "tiles"), 0);
    ASSERT_GT(c64.packets, 0u);
    EXPECT_GT(c64.packet_rays, 32 * c64.packets) << "a tile should walk more than 32 rays";
    EXPECT_LT(c64.node_visits, c8.node_visits) << "a tile should visit fewer cells than its 8 packets";
}


TEST(NTreePacket, SettingsRecordTheWidthAndTheCone) {
    EXPECT_EQ(ntree_packet_settings(), "packet_width=8,packet_cone=0.95");
    EXPECT_EQ(std::string(kPacketLookupNames[int(PacketLookup::kPacket)]), "packet");
    EXPECT_EQ(std::string(kPacketLookupNames[int(PacketLookup::kRay)]), "ray");
}

}  // namespace
}  // namespace lsb
