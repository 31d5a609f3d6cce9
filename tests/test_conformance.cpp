// Conformance of every in-house structure of the registry (HARNESS.md, "Exactness"): made
// from its structure argument, traced through the harness's own loop (harness/trace.h), it
// must agree with `bruteforce` bit for bit (same primitive, same float t, same occluded flag)
// on adversarial scenes and rays, give the same answers and cost counters with 1 and 2
// threads, and leave untraceable rays as counted misses.
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "baselines/bruteforce_accel.h"
#include "harness/registry.h"
#include "harness/trace.h"
#include "tests/support/bit_exact.h"
#include "tests/support/test_scenes.h"

namespace lsb {
namespace {

using namespace lsb::testing;

/// Every in-house structure at its defaults and at the corners of its parameters.
const char* const kSpecs[] = {
    "grid:res=1",        "grid:res=13",          "grid",
    "octree:depth=1",    "octree:depth=6,leaf=1", "octree",
    "ntree:N=2,d=3",     "ntree:N=5,d=2",        "ntree:N=16,d=1", "ntree",
    "linespace:N=3,d=3", "linespace:N=8,d=2",    "linespace:N=2,d=1", "linespace:N=2,d=3", "linespace",
    "linespace:N=4,d=3,share=10",                 "linespace:share=10",
    "linespace:N=3,d=3,mode=table",  "linespace:N=8,d=2,mode=table", "linespace:N=5,d=3,mode=table,M=2",
    "linespace:N=2,d=3,mode=table",  "linespace:mode=table",          "ntree:N=4,d=3,leaf=1",
    "linespace:N=4,d=3,leaf=2,mode=table,M=4", "ntree:N=3,d=3,leaf=2,dense=1", "linespace:N=4,d=3,leaf=4,dense=1",
    "linespace:N=5,d=2,dense=1,mode=table",
    // Cell expansion alone, on a dense tree, with each line space and with tiny leaves (deep
    // trees, many small boxes).
    "ntree:N=4,d=3,expand=1",        "ntree:N=16,d=2,expand=1",       "ntree:N=3,d=3,leaf=2,dense=1,expand=1",
    "linespace:N=4,d=3,expand=1",    "linespace:N=5,d=3,mode=table,expand=1", "ntree:N=2,d=3,leaf=1,expand=1",
    "linespace:N=8,d=2,leaf=2,mode=table,M=4,expand=1",
    // N and the leaves by the cost model: every candidate N, deep caps, with each skip.
    "ntree:N=12,d=6,auto=1",         "ntree:N=4,d=8,auto=1",          "linespace:N=6,d=5,auto=1",
    "linespace:N=8,d=4,mode=table,auto=1", "ntree:N=5,d=4,dense=1,expand=1,auto=1", "linespace:N=2,d=3,auto=1",
    // Packets of 8 rays (the adversarial rays mostly walk alone; test_ntree_packet.cpp has coherent ones).
    "ntree:N=4,d=3,packet=8",        "ntree:N=2,d=3,leaf=1,packet=8", "ntree:N=3,d=3,leaf=2,dense=1,packet=8",
    "linespace:N=5,d=3,packet=8",    "linespace:N=4,d=3,leaf=4,dense=1,packet=8", "linespace:N=6,d=5,auto=1,packet=8",
    "linespace:N=5,d=3,packet=8,lookup=packet", "linespace:N=4,d=3,leaf=4,dense=1,packet=8,lookup=packet",
    // Tiles of 64 rays walked as one frustum (ntree_tile_walk.h), in packets of 8 where they spread.
    "ntree:N=4,d=3,packet=64",       "ntree:N=2,d=3,leaf=1,packet=64", "ntree:N=3,d=3,leaf=2,dense=1,packet=64",
    "linespace:N=5,d=3,packet=64",   "linespace:N=6,d=5,auto=1,packet=64", "linespace:N=5,d=3,packet=64,lookup=packet",
    "linespace:N=5,d=3,packet=64,lookup=tile", "linespace:N=4,d=3,leaf=4,dense=1,packet=64,lookup=tile",
};

/// Structures the suite does not cover: the reference itself, and Embree (not bit-exact).
const std::set<std::string> kNotInHouse = {"bruteforce", "embree"};

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

std::string test_name(const std::string& spec) {
    std::string out;
    for (char c : spec) out += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
    return out;
}

/// Rays on and along the bounds: from the corners, along the edges and inside the faces,
/// aimed at the corners, and segments that end exactly on a face.
std::vector<Ray> bounds_rays(const Scene& scene) {
    std::vector<Ray> rays;
    const Aabb b = scene.bounds.is_empty() ? Aabb{Vec3(-1.0f), Vec3(1.0f)} : scene.bounds;
    const Vec3 centre = (b.lo + b.hi) * 0.5f, ext = max(b.extent(), Vec3(0.25f));
    for (int corner = 0; corner < 8; ++corner) {
        const Vec3 c(corner & 1 ? b.hi.x : b.lo.x, corner & 2 ? b.hi.y : b.lo.y, corner & 4 ? b.hi.z : b.lo.z);
        rays.push_back({c, 0.0f, centre - c, kInf});             // corner to centre and beyond
        rays.push_back({c + (c - centre), 0.0f, centre - c, kInf});  // aimed at the corner from outside
        for (int axis = 0; axis < 3; ++axis) {
            Vec3 along(0.0f);
            along[axis] = c[axis] == b.lo[axis] ? 1.0f : -1.0f;
            rays.push_back({c, 0.0f, along, kInf});  // along an edge of the bounds
            Vec3 in_face = centre - c;
            in_face[axis] = 0.0f;
            rays.push_back({c, 0.0f, in_face, kInf});  // inside a face, across it
        }
    }
    for (int axis = 0; axis < 3; ++axis)
        for (int side = 0; side < 2; ++side) {
            Vec3 o = centre, d(0.0f);
            o[axis] = side ? b.hi[axis] + ext[axis] : b.lo[axis] - ext[axis];
            d[axis] = side ? -1.0f : 1.0f;
            rays.push_back({o, 0.0f, d, ext[axis]});  // stops exactly on the face
            rays.push_back({o, ext[axis], d, kInf});  // starts exactly on the face
            Vec3 on = centre;
            on[axis] = side ? b.hi[axis] : b.lo[axis];
            Vec3 graze(0.3f, 0.7f, 0.2f);
            graze[axis] = 0.0f;
            rays.push_back({on, 0.0f, graze, kInf});   // lies in the face plane
            rays.push_back({on, 0.0f, -graze, kInf});
        }
    return rays;
}

/// The adversarial, random and aimed rays of tests/support/test_scenes.h and bounds_rays():
/// every ray the suite traces on a scene.
std::vector<Ray> conformance_rays(const Scene& scene, std::uint32_t seed) {
    std::vector<Ray> rays = adversarial_rays(scene, seed, {}, 400);
    const auto more = random_rays(seed + 1, 300);
    rays.insert(rays.end(), more.begin(), more.end());
    if (!scene.bounds.is_empty()) {
        const auto aimed = aimed_rays(scene, seed + 2, 300);
        rays.insert(rays.end(), aimed.begin(), aimed.end());
    }
    const auto edges = bounds_rays(scene);
    rays.insert(rays.end(), edges.begin(), edges.end());
    return rays;
}

/// Answers through the harness's trace loop, with the counters of each pass.
struct Traced : Answers {
    TraceCounters closest_counters, occluded_counters;
};

Traced trace(const Accel& accel, const TraceableRays& rays, int threads) {
    Traced t;
    trace_closest(accel, rays, threads, t.hits, &t.closest_counters);
    trace_occluded(accel, rays, threads, t.occluded, &t.occluded_counters);
    return t;
}

void expect_same_counters(const TraceCounters& a, const TraceCounters& b, const std::string& what) {
    EXPECT_EQ(a.node_visits, b.node_visits) << what;
    EXPECT_EQ(a.prim_tests, b.prim_tests) << what;
    EXPECT_EQ(a.ls_lookups, b.ls_lookups) << what;
    EXPECT_EQ(a.ls_skips, b.ls_skips) << what;
}

class Conformance : public ::testing::TestWithParam<const char*> {
protected:
    std::unique_ptr<Accel> make() const { return make_accel(parse_accel_spec(GetParam())); }

    /// Builds the structure (2 threads) and brute force over `scene`, traces `batch` with
    /// both through trace_closest/trace_occluded, and checks every ray bit for bit. Returns
    /// the brute-force answers.
    Traced check(const Scene& scene, const std::vector<Ray>& batch) {
        auto accel = make();
        build_accel(*accel, scene, BuildOptions{2, 0});
        auto reference = make_bruteforce_accel();
        build_accel(*reference, scene, BuildOptions{1, 0});
        const TraceableRays rays = select_traceable(batch);
        const Traced want = trace(*reference, rays, 1);
        const Traced got = trace(*accel, rays, 2);
        expect_bit_exact(want, got, batch, std::string(GetParam()) + " on " + scene.name);
        return want;
    }
};

TEST_P(Conformance, EmptySceneMissesEverything) {
    Scene empty;
    empty.name = "empty";
    empty.finalize();
    const Traced want = check(empty, conformance_rays(empty, 1));
    EXPECT_EQ(hit_count(want), 0);
}

TEST_P(Conformance, OneTriangle) {
    const Scene scene = single_triangle();
    EXPECT_GT(hit_count(check(scene, conformance_rays(scene, 2))), 50);
}

TEST_P(Conformance, ClosedIcosphereHitsEveryRayFromInside) {
    const Scene scene = icosphere(2, Vec3(0.1f, -0.2f, 0.3f), 1.0f);
    std::vector<Ray> rays = rays_from_inside(3, 1500, Vec3(-0.4f, -0.7f, -0.2f), Vec3(0.6f, 0.3f, 0.8f));
    for (Vec3 axis : {Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0), Vec3(0, 0, 1), Vec3(0, 0, -1)})
        rays.push_back({Vec3(0.1f, -0.2f, 0.3f), 0.0f, axis, kInf});  // from the centre, through vertices
    const Traced want = check(scene, rays);
    EXPECT_EQ(hit_count(want), int(rays.size())) << "brute force itself is not watertight here";
}

TEST_P(Conformance, TriangleSoup) {
    const Scene scene = triangle_soup(4, 300, 0.3f);
    EXPECT_GT(hit_count(check(scene, conformance_rays(scene, 4))), 200);
}

TEST_P(Conformance, MixedTrianglesAndSpheres) {
    const Scene scene = mixed_scene(5);
    EXPECT_GT(hit_count(check(scene, conformance_rays(scene, 5))), 200);
    Scene soup = triangle_soup(6, 200, 0.1f, kUnitCube);
    append(soup, random_spheres(7, 50, 0.08f, kUnitCube));
    soup = finalized(std::move(soup), "soup and spheres");
    EXPECT_GT(hit_count(check(soup, conformance_rays(soup, 6))), 100);
}

TEST_P(Conformance, FlatSceneAtZEqualsZero) {
    const Scene scene = flat_scene(8);
    ASSERT_EQ(scene.bounds.lo.z, 0.0f);
    ASSERT_EQ(scene.bounds.hi.z, 0.0f);
    std::vector<Ray> rays = conformance_rays(scene, 8);
    std::mt19937 rng(8);
    for (int i = 0; i < 200; ++i) {  // down onto the plane, and inside it
        const Vec3 p = random_point(rng, Vec3(-1.2f, -1.2f, 0.0f), Vec3(1.2f, 1.2f, 0.0f));
        rays.push_back({p + Vec3(0.0f, 0.0f, 1.0f), 0.0f, Vec3(0.0f, 0.0f, -1.0f), kInf});
        rays.push_back({p, 0.0f, Vec3(random_direction(rng).x, random_direction(rng).y, 0.0f), kInf});
    }
    EXPECT_GT(hit_count(check(scene, rays)), 200);
}

TEST_P(Conformance, SegmentsEndingAndStartingExactlyAtHits) {
    // tfar and tnear set to brute force's own hit distances (and the floats next to them):
    // the closed interval [tnear, tfar] must be honoured the same way everywhere.
    const Scene scene = mixed_scene(9);
    const std::vector<Ray> base = conformance_rays(scene, 9);
    const Traced first = check(scene, base);
    std::vector<Ray> clipped;
    for (std::size_t i = 0; i < base.size(); ++i) {
        if (!first.hits[i].found() || !is_traceable(base[i])) continue;
        const float t = first.hits[i].t;
        Ray r = base[i];
        r.tfar = t;
        clipped.push_back(r);
        r.tfar = std::nextafter(t, 0.0f);
        if (r.tfar >= r.tnear) clipped.push_back(r);
        r = base[i];
        r.tnear = t;
        clipped.push_back(r);
        r.tnear = std::nextafter(t, kInf);
        clipped.push_back(r);
        r.tnear = r.tfar = t;  // an empty-length segment exactly at the hit
        clipped.push_back(r);
    }
    ASSERT_GT(clipped.size(), 500u);
    check(scene, clipped);
}

TEST_P(Conformance, OneAndTwoThreadsGiveTheSameAnswersAndCounters) {
    const Scene scene = mixed_scene(10);
    const std::vector<Ray> batch = conformance_rays(scene, 10);
    ASSERT_GT(batch.size(), 4 * kChunkRays);  // several chunks, so two threads share the work
    auto accel = make();
    build_accel(*accel, scene, BuildOptions{1, 0});
    auto rebuilt = make();
    build_accel(*rebuilt, scene, BuildOptions{2, 0});
    const TraceableRays rays = select_traceable(batch);
    const Traced one = trace(*accel, rays, 1);
    const Traced two = trace(*accel, rays, 2);
    const Traced again = trace(*rebuilt, rays, 2);  // built with 2 threads: the same structure
    for (const Traced* other : {&two, &again}) {
        const std::string what = other == &two ? "traced with 2 threads" : "built and traced with 2 threads";
        expect_bit_exact(one, *other, batch, what);
        expect_same_counters(one.closest_counters, other->closest_counters, what + ", closest hit");
        expect_same_counters(one.occluded_counters, other->occluded_counters, what + ", any hit");
    }
    const CounterSupport support = accel->counter_support();
    if (support.node_visits) {
        EXPECT_GT(one.closest_counters.node_visits, 0u);
    }
    if (support.prim_tests) {
        EXPECT_GT(one.closest_counters.prim_tests, 0u);
    }
    // Counting never changes an answer: the timed pass (no counters) gives the same hits.
    std::vector<Hit> uncounted;
    trace_closest(*accel, rays, 2, uncounted, nullptr);
    for (std::size_t i = 0; i < batch.size(); ++i) {
        ASSERT_EQ(uncounted[i].prim, one.hits[i].prim) << "ray " << i;
        ASSERT_TRUE(same_bits(uncounted[i].t, one.hits[i].t)) << "ray " << i;
    }
}

TEST_P(Conformance, UntraceableRaysAreCountedMisses) {
    const Scene scene = icosphere(1, Vec3(0.0f), 1.0f);
    const Ray good{Vec3(0.0f), 0.0f, Vec3(0.3f, 0.4f, 0.5f), kInf};  // from inside: always hits
    std::vector<Ray> bad;
    for (int axis = 0; axis < 3; ++axis)
        for (float v : {kNaN, kInf, -kInf}) {
            Ray r = good;
            r.org[axis] = v;
            bad.push_back(r);
            r = good;
            r.dir[axis] = v;
            bad.push_back(r);
        }
    bad.push_back({Vec3(0.0f), 0.0f, Vec3(0.0f), kInf});                   // zero direction
    bad.push_back({Vec3(0.0f), 0.0f, Vec3(-0.0f, 0.0f, -0.0f), kInf});     // negative zeros
    bad.push_back({Vec3(0.0f), 2.0f, good.dir, 1.0f});                      // tnear > tfar
    bad.push_back({Vec3(0.0f), -1.0f, good.dir, kInf});                     // tnear < 0
    bad.push_back({Vec3(0.0f), kNaN, good.dir, kInf});
    bad.push_back({Vec3(0.0f), 0.0f, good.dir, kNaN});
    bad.push_back({Vec3(0.0f), kInf, good.dir, kInf});                      // tnear = inf
    std::vector<Ray> batch;
    std::vector<bool> is_bad;
    std::size_t next_bad = 0;
    for (std::size_t i = 0; i < 3 * kChunkRays; ++i) {  // every 7th is bad, over several chunks
        const bool b = i % 7 == 3;
        batch.push_back(b ? bad[next_bad++ % bad.size()] : good);
        is_bad.push_back(b);
    }
    std::size_t bad_count = 0;
    for (std::size_t i = 0; i < batch.size(); ++i) {
        bad_count += is_bad[i];
        EXPECT_EQ(is_traceable(batch[i]), !is_bad[i]) << describe(batch[i]);
    }
    ASSERT_GT(bad_count, bad.size());

    const TraceableRays rays = select_traceable(batch);
    EXPECT_EQ(rays.total, batch.size());
    EXPECT_EQ(rays.untraceable(), bad_count);
    auto accel = make();
    build_accel(*accel, scene, BuildOptions{2, 0});
    for (int threads : {1, 2}) {
        const Traced t = trace(*accel, rays, threads);
        ASSERT_EQ(t.hits.size(), batch.size());
        ASSERT_EQ(t.occluded.size(), batch.size());
        for (std::size_t i = 0; i < batch.size(); ++i) {
            if (is_bad[i]) {
                EXPECT_FALSE(t.hits[i].found()) << describe(batch[i]);
                EXPECT_EQ(t.hits[i].t, kInf) << describe(batch[i]);
                EXPECT_EQ(t.occluded[i], 0) << describe(batch[i]);
            } else {
                EXPECT_TRUE(t.hits[i].found()) << "ray " << i;
                EXPECT_EQ(t.occluded[i], 1) << "ray " << i;
            }
        }
    }
    check(scene, batch);  // and brute force agrees on every one of them
}

INSTANTIATE_TEST_SUITE_P(Registry, Conformance, ::testing::ValuesIn(kSpecs),
                         [](const auto& info) { return test_name(info.param); });

TEST(ConformanceCoverage, EveryInHouseStructureOfTheRegistryIsCovered) {
    // accel_help() has one line per structure: two blanks, the name, its description.
    std::istringstream help(accel_help());
    std::set<std::string> covered;
    for (const char* spec : kSpecs) covered.insert(parse_accel_spec(spec).name);
    int structures = 0;
    for (std::string line; std::getline(help, line);) {
        std::istringstream words(line);
        std::string name;
        if (!(words >> name)) continue;
        ++structures;
        if (kNotInHouse.count(name)) continue;
        EXPECT_TRUE(covered.count(name)) << "structure '" << name << "' of the registry has no conformance spec";
    }
    EXPECT_GE(structures, 6);
}

}  // namespace
}  // namespace lsb
