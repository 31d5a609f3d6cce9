// Far cameras: recorded rays moved back along their direction by 10 to 10,000 scene diagonals
// are still answered as Embree answers them (the exactness rule's tolerance scales with the
// magnitudes involved) and, by every in-house structure, bit for bit as the brute force answers
// them (far rays are computed from near the scene: DESIGN.md, "Far rays"; each structure walks
// from the near frame through core/near_walk.h, the frame itself is test_far_ray.cpp's).
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <string>
#include <vector>

#include "harness/built_accel.h"
#include "harness/exactness.h"
#include "harness/trace.h"
#include "io/scene_loader.h"
#include "rays/recorder.h"

using namespace lsb;

namespace {

constexpr double kDistances[] = {10, 100, 1000, 10000};  // in scene diagonals

/// The batch with every ray's origin moved back by `distance` along its direction; a shadow
/// ray's tfar grows by as much, so that it still ends at its light.
std::vector<Ray> moved_back(const std::vector<Ray>& rays, double distance) {
    std::vector<Ray> out;
    out.reserve(rays.size());
    for (Ray r : rays) {
        const double len = std::sqrt(double(r.dir.x) * r.dir.x + double(r.dir.y) * r.dir.y + double(r.dir.z) * r.dir.z);
        for (int a = 0; a < 3; ++a) r.org[a] = float(double(r.org[a]) - double(r.dir[a]) / len * distance);
        if (std::isfinite(r.tfar)) r.tfar = float(double(r.tfar) + distance / len);
        out.push_back(r);
    }
    return out;
}

struct FarScene {
    std::string name;
    std::vector<std::string> structures;
};

/// Three scenes of three kinds: a scanned mesh, an architectural model, spheres.
const FarScene kScenes[] = {
    {"bunny", {"grid", "octree", "ntree:N=8,d=3", "linespace:N=8,d=3", "linespace:N=8,d=3,share=10"}},
    {"sponza", {"grid", "octree", "ntree:N=8,d=3", "linespace:N=8,d=3"}},
    {"sphereflake:4", {"grid", "octree", "ntree:N=8,d=3", "linespace:N=8,d=3"}},
};

class FarRays : public ::testing::TestWithParam<FarScene> {};

TEST_P(FarRays, MatchEmbreeAndAreBitForBitTheBruteForcesAtEveryDistance) {
    const FarScene& param = GetParam();
    const Scene scene = load_scene(param.name);
    const BuiltAccel embree = build_structure(parse_accel_spec("embree"), scene, {2, 0});
    const BuiltAccel brute = build_structure(parse_accel_spec("bruteforce"), scene, {2, 0});
    std::vector<BuiltAccel> built;
    for (const std::string& s : param.structures) built.push_back(build_structure(parse_accel_spec(s), scene, {2, 0}));
    const auto tracer = [&](std::span<const Ray> r, std::span<Hit> h) { trace_closest_compact(*embree.accel, r, 2, h, nullptr); };
    const std::vector<RayBatch> batches = record_workload(scene, tracer, {32, 1, 1, 0});  // primary, bounce1, shadow
    const ExactnessRule rule = ExactnessRule::for_scene(scene);
    const double diagonal = scene.bounds.diagonal();

    for (const double k : kDistances) {
        for (const RayBatch& b : batches) {
            const std::vector<Ray> moved = moved_back(b.rays, k * diagonal);
            const TraceableRays rays = select_traceable(moved);
            ASSERT_EQ(rays.untraceable(), 0u);
            const std::string where = param.name + " " + batch_name(b.kind) + " at " + std::to_string(int(k)) + " diagonals";
            if (is_any_hit(b.kind)) {
                std::vector<std::uint8_t> ref, want;
                trace_occluded(*embree.accel, rays, 2, ref, nullptr);
                trace_occluded(*brute.accel, rays, 2, want, nullptr);
                for (const BuiltAccel& s : built) {
                    std::vector<std::uint8_t> got;
                    trace_occluded(*s.accel, rays, 2, got, nullptr);
                    std::size_t mismatches = 0, differ = 0;
                    for (std::size_t i = 0; i < got.size(); ++i) {
                        differ += got[i] != want[i];
                        if (got[i] == ref[i]) continue;
                        Hit occluder;
                        (got[i] ? *s.accel : *embree.accel).intersect(std::span(&moved[i], 1), std::span(&occluder, 1), nullptr);
                        mismatches += compare_occluded(scene, rule, moved[i], got[i], ref[i], occluder) == Verdict::mismatch;
                    }
                    EXPECT_EQ(mismatches, 0u) << s.spec.canonical() << ", " << where;
                    EXPECT_EQ(differ, 0u) << s.spec.canonical() << " against the brute force, " << where;
                }
                continue;
            }
            std::vector<Hit> ref, want;
            trace_closest(*embree.accel, rays, 2, ref, nullptr);
            trace_closest(*brute.accel, rays, 2, want, nullptr);
            std::size_t hits = 0;
            for (const Hit& h : want) hits += h.found();
            EXPECT_GT(hits, want.size() / 10) << where << ": the moved rays must still hit the scene";
            for (const BuiltAccel& s : built) {
                std::vector<Hit> got;
                trace_closest(*s.accel, rays, 2, got, nullptr);
                std::size_t mismatches = 0, differ = 0;
                for (std::size_t i = 0; i < got.size(); ++i) {
                    mismatches += compare_closest(scene, rule, moved[i], got[i], ref[i]) == Verdict::mismatch;
                    differ += got[i].prim != want[i].prim ||
                              std::bit_cast<std::uint32_t>(got[i].t) != std::bit_cast<std::uint32_t>(want[i].t);
                }
                EXPECT_EQ(mismatches, 0u) << s.spec.canonical() << ", " << where;
                EXPECT_EQ(differ, 0u) << s.spec.canonical() << " against the brute force, " << where;
            }
        }
    }
}

INSTANTIATE_TEST_SUITE_P(Scenes, FarRays, ::testing::ValuesIn(kScenes),
                         [](const ::testing::TestParamInfo<FarScene>& info) {
                             std::string n = info.param.name;
                             for (char& c : n)
                                 if (c == ':') c = '_';
                             return n;
                         });

TEST(FarRaysLineSpace, FarRaysStillUseTheLineSpacesSkips) {
    // Computed from near the scene, a far ray's points have a near ray's error, so the line
    // space's lookups stay trusted (DESIGN.md, "Why a line-space skip never loses a hit").
    const Scene scene = load_scene("sphereflake:3");
    const BuiltAccel ls = build_structure(parse_accel_spec("linespace:N=4,d=3"), scene, {2, 0});
    const BuiltAccel embree = build_structure(parse_accel_spec("embree"), scene, {2, 0});
    const auto tracer = [&](std::span<const Ray> r, std::span<Hit> h) { trace_closest_compact(*embree.accel, r, 2, h, nullptr); };
    const RayBatch primary = record_workload(scene, tracer, {32, 0, 0, 0}).front();
    TraceCounters near_counters, far_counters;
    std::vector<Hit> hits;
    trace_closest(*ls.accel, select_traceable(primary.rays), 2, hits, &near_counters);
    trace_closest(*ls.accel, select_traceable(moved_back(primary.rays, 1e4 * scene.bounds.diagonal())), 2, hits,
                  &far_counters);
    EXPECT_GT(near_counters.ls_skips, 0u);
    EXPECT_GT(far_counters.ls_lookups, 0u);
}

}  // namespace
