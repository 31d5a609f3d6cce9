// The two references agree: bruteforce and Embree on recorded batches of small scenes.
#include <gtest/gtest.h>

#include "baselines/bruteforce_accel.h"
#include "baselines/embree_accel.h"
#include "harness/exactness.h"
#include "harness/trace.h"
#include "rays/recorder.h"
#include "tests/support/test_scenes.h"

#include <cstring>

using namespace lsb;
using namespace lsb::testing;

namespace {

/// What both references trace: an icosphere among triangles and spheres in the unit cube, with
/// the default views and lights.
Scene reference_scene() {
    Scene s = icosphere(2, Vec3(0.5f, 0.5f, 0.5f), 0.3f);
    append(s, triangle_soup(21, 200, 0.06f, kUnitCube));
    append(s, random_spheres(22, 60, 0.04f, kUnitCube));
    s = finalized(std::move(s), "icosphere, soup and spheres");
    s.add_default_views_and_lights();
    return s;
}

struct Mismatches {
    std::uint64_t mismatches = 0, ties = 0, hits = 0;
};

Mismatches compare_all(const Scene& scene, const Accel& a, const Accel& ref, const std::vector<RayBatch>& batches) {
    const auto rule = ExactnessRule::for_scene(scene);
    Mismatches m;
    for (const RayBatch& b : batches) {
        const auto rays = select_traceable(b.rays);
        if (is_any_hit(b.kind)) {
            std::vector<std::uint8_t> x, y;
            trace_occluded(a, rays, 2, x, nullptr);
            trace_occluded(ref, rays, 2, y, nullptr);
            for (std::size_t i = 0; i < x.size(); ++i) {
                Hit occluder;
                (x[i] ? a : ref).intersect(std::span(&b.rays[i], 1), std::span(&occluder, 1), nullptr);
                const Verdict v = compare_occluded(scene, rule, b.rays[i], x[i], y[i], occluder);
                m.mismatches += v == Verdict::mismatch;
                m.ties += v == Verdict::tie;
                m.hits += x[i];
            }
            continue;
        }
        std::vector<Hit> x, y;
        trace_closest(a, rays, 2, x, nullptr);
        trace_closest(ref, rays, 2, y, nullptr);
        for (std::size_t i = 0; i < x.size(); ++i) {
            const Verdict v = compare_closest(scene, rule, b.rays[i], x[i], y[i]);
            m.mismatches += v == Verdict::mismatch;
            m.ties += v == Verdict::tie;
            m.hits += x[i].found();
        }
    }
    return m;
}

}  // namespace

TEST(Reference, BruteforceAgreesWithEmbreeOnRecordedBatches) {
    const Scene scene = reference_scene();
    auto bf = make_bruteforce_accel();
    auto em = make_embree_accel();
    build_accel(*bf, scene, {2, 0});
    build_accel(*em, scene, {2, 0});
    const auto trace = [&](std::span<const Ray> r, std::span<Hit> h) { trace_closest_compact(*bf, r, 2, h, nullptr); };
    for (int view = 0; view < 3; ++view) {
        RecordConfig c{48, 4, 3, view};
        c.workload = Workload::all;
        const auto batches = record_workload(scene, trace, c);
        ASSERT_EQ(batches.size(), 11u);  // primary, bounce1..4, shadow, diffuse1..3, ao, random
        const Mismatches m = compare_all(scene, *bf, *em, batches);
        EXPECT_EQ(m.mismatches, 0u) << "view " << view;
        EXPECT_GT(m.hits, 200u) << "the workload must actually hit something";
    }
}

TEST(Reference, RecordingIsDeterministicAndThreadCountIndependent) {
    const Scene scene = reference_scene();
    auto bf = make_bruteforce_accel();
    build_accel(*bf, scene, {2, 0});
    auto record = [&](int threads) {
        const auto trace = [&](std::span<const Ray> r, std::span<Hit> h) {
            trace_closest_compact(*bf, r, threads, h, nullptr);
        };
        RecordConfig c{32, 3, 3, 0};
        c.workload = Workload::all;  // the random numbers too: keyed by pixel, not by thread
        return record_workload(scene, trace, c);
    };
    const auto a = record(1), b = record(2);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k) {
        ASSERT_EQ(a[k].rays.size(), b[k].rays.size());
        EXPECT_EQ(std::memcmp(a[k].rays.data(), b[k].rays.data(), a[k].rays.size() * sizeof(Ray)), 0);
    }
}

TEST(Reference, SecondaryRaysDoNotRehitTheirOwnSurface) {
    const Scene scene = icosphere(3, Vec3(0), 1.0f);
    auto bf = make_bruteforce_accel();
    build_accel(*bf, scene, {2, 0});
    const auto trace = [&](std::span<const Ray> r, std::span<Hit> h) { trace_closest_compact(*bf, r, 2, h, nullptr); };
    Scene lit = scene;
    lit.add_default_views_and_lights();
    const auto batches = record_workload(lit, trace, {32, 1, 3, 0});
    // Outside a convex sphere, a mirror bounce and a shadow ray towards a lit side hit nothing.
    for (const RayBatch& b : batches) {
        if (b.kind == BatchKind::primary) continue;
        const auto rays = select_traceable(b.rays);
        std::vector<Hit> hits;
        trace_closest(*bf, rays, 2, hits, nullptr);
        std::size_t hit_count = 0;
        for (const Hit& h : hits) hit_count += h.found() ? 1 : 0;
        EXPECT_EQ(hit_count, 0u) << batch_name(b.kind);
        EXPECT_GT(b.rays.size(), 100u);
    }
}

TEST(Recorder, IncoherentWorkloadHasTheDocumentedBatchesAndCoherenceOrder) {
    const Scene scene = reference_scene();
    auto bf = make_bruteforce_accel();
    build_accel(*bf, scene, {2, 0});
    const auto trace = [&](std::span<const Ray> r, std::span<Hit> h) { trace_closest_compact(*bf, r, 2, h, nullptr); };
    RecordConfig c{32, 2, 3, 0};
    c.workload = Workload::diffuse;
    c.diffuse_bounces = 2;
    c.ao_rays = 3;
    c.ao_distance = 0.25f;
    const auto batches = record_workload(scene, trace, c);
    ASSERT_EQ(batches.size(), 5u);
    EXPECT_EQ(batches[0].kind, BatchKind::primary);
    EXPECT_EQ(batches[1].kind, diffuse_kind(1));
    EXPECT_EQ(batches[2].kind, diffuse_kind(2));
    EXPECT_EQ(batches[3].kind, BatchKind::ao);
    EXPECT_EQ(batches[4].kind, BatchKind::random);
    // One diffuse ray per primary hit, ao_rays ao rays each, one random ray per pixel.
    std::vector<Hit> hits(batches[0].rays.size());
    trace(batches[0].rays, hits);
    std::size_t found = 0;
    for (const Hit& h : hits) found += h.found();
    EXPECT_EQ(batches[1].rays.size(), found);
    EXPECT_LE(batches[2].rays.size(), batches[1].rays.size());
    EXPECT_EQ(batches[3].rays.size(), 3 * found);
    EXPECT_EQ(batches[4].rays.size(), 32u * 32u);
    const float ao_tfar = 0.25f * scene.bounds.diagonal();
    for (const Ray& r : batches[3].rays) ASSERT_EQ(r.tfar, ao_tfar);
    EXPECT_EQ(batches[3].params.ao_rays, 3u);
    EXPECT_EQ(batches[1].params.bounces, 2u);
    for (const Ray& r : batches[4].rays) ASSERT_TRUE(scene.bounds.contains(r.org));
    // Coherence from the rays alone: primary the most coherent, random the least.
    const double primary = batch_coherence(batches[0].rays), random = batch_coherence(batches[4].rays);
    for (std::size_t k = 1; k < batches.size(); ++k) {
        EXPECT_LE(batch_coherence(batches[k].rays), primary) << batch_name(batches[k].kind);
        if (k < 4) {
            EXPECT_GE(batch_coherence(batches[k].rays), random) << batch_name(batches[k].kind);
        }
    }
    EXPECT_GT(primary, 0.9);
}

TEST(Recorder, CosineDirectionsLieInTheHemisphereWithCosineDensity) {
    const Vec3 n = normalize(Vec3(0.3f, -0.8f, 0.5f));
    double mean_cos = 0;
    const int count = 20000;
    for (int i = 0; i < count; ++i) {
        const auto [u1, u2] = random_pair(5, 1, std::uint64_t(i), 0);
        const Vec3 d = cosine_direction(n, u1, u2);
        ASSERT_NEAR(length(d), 1.0f, 1e-5f);
        ASSERT_GE(dot(d, n), -1e-6f);
        mean_cos += dot(d, n);
    }
    EXPECT_NEAR(mean_cos / count, 2.0 / 3.0, 0.01);  // E[cos] of a cosine-weighted hemisphere
    // The generator is a function of its key.
    EXPECT_EQ(random_pair(5, 1, 7, 2), random_pair(5, 1, 7, 2));
    EXPECT_NE(random_pair(5, 1, 7, 2), random_pair(5, 1, 7, 3));
}
