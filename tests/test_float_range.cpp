// The supported range (core/float_range.h; DESIGN.md, "The supported range"): inside it every
// structure traces correctly (0 mismatches against Embree, bit for bit the brute force), at
// tiny and huge scales, far from the origin, for flat scenes and for bounds that are a line or
// a point; outside it a scene or a ray is refused with exit 2 and the limit in the message,
// before Embree or any structure sees it.
#include <gtest/gtest.h>
#include <unistd.h>

#include <bit>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/float_range.h"
#include "harness/built_accel.h"
#include "harness/exactness.h"
#include "harness/trace.h"
#include "io/scene_loader.h"
#include "rays/batch_file.h"
#include "rays/recorder.h"
#include "tests/support/lsbench_process.h"
#include "tests/support/test_scenes.h"

using namespace lsb;
namespace fs = std::filesystem;

namespace {

const char* const kStructures[] = {"grid", "octree", "ntree:N=4,d=3", "linespace:N=4,d=3"};

/// Records the workload of the scene's first default view with Embree and checks every
/// structure on it: 0 mismatches against Embree and bit for bit the brute force. Returns the
/// closest hits of the primary batch, so a case can check that it tested something.
std::size_t expect_traced_correctly(Scene scene, const std::string& what) {
    SCOPED_TRACE(what);
    scene.add_default_views_and_lights();
    const BuiltAccel embree = build_structure(parse_accel_spec("embree"), scene, {2, 0});
    const BuiltAccel brute = build_structure(parse_accel_spec("bruteforce"), scene, {2, 0});
    const auto tracer = [&](std::span<const Ray> r, std::span<Hit> h) { trace_closest_compact(*embree.accel, r, 2, h, nullptr); };
    const std::vector<RayBatch> batches = record_workload(scene, tracer, {24, 2, 3, 0});
    const ExactnessRule rule = ExactnessRule::for_scene(scene);
    std::size_t primary_hits = 0;
    for (const char* spec : kStructures) {
        const BuiltAccel s = build_structure(parse_accel_spec(spec), scene, {2, 0});
        for (const RayBatch& b : batches) {
            check_rays_in_range(b.rays, "recorded");  // the recorder stays inside the range
            const TraceableRays rays = select_traceable(b.rays);
            const std::string where = std::string(spec) + " " + batch_name(b.kind);
            std::size_t mismatches = 0, differ = 0;
            if (is_any_hit(b.kind)) {
                std::vector<std::uint8_t> got, ref, want;
                trace_occluded(*s.accel, rays, 2, got, nullptr);
                trace_occluded(*embree.accel, rays, 2, ref, nullptr);
                trace_occluded(*brute.accel, rays, 2, want, nullptr);
                for (std::size_t i = 0; i < got.size(); ++i) {
                    differ += got[i] != want[i];
                    if (got[i] == ref[i]) continue;
                    Hit occluder;
                    (got[i] ? *s.accel : *embree.accel).intersect(std::span(&b.rays[i], 1), std::span(&occluder, 1), nullptr);
                    mismatches += compare_occluded(scene, rule, b.rays[i], got[i], ref[i], occluder) == Verdict::mismatch;
                }
            } else {
                std::vector<Hit> got, ref, want;
                trace_closest(*s.accel, rays, 2, got, nullptr);
                trace_closest(*embree.accel, rays, 2, ref, nullptr);
                trace_closest(*brute.accel, rays, 2, want, nullptr);
                for (std::size_t i = 0; i < got.size(); ++i) {
                    mismatches += compare_closest(scene, rule, b.rays[i], got[i], ref[i]) == Verdict::mismatch;
                    differ += got[i].prim != want[i].prim ||
                              std::bit_cast<std::uint32_t>(got[i].t) != std::bit_cast<std::uint32_t>(want[i].t);
                    if (b.kind == BatchKind::primary && spec == kStructures[0]) primary_hits += got[i].found();
                }
            }
            EXPECT_EQ(mismatches, 0u) << where;
            EXPECT_EQ(differ, 0u) << where << " against the brute force";
        }
    }
    return primary_hits;
}

Scene sphere_of_triangles(Vec3 center, float radius) { return lsb::testing::icosphere(2, center, radius); }

Scene spheres_at(Vec3 center, float radius) {
    Scene s;
    s.name = "spheres";
    for (int i = 0; i < 5; ++i) {
        const float a = float(i) * 1.3f;
        s.spheres.push_back({center + Vec3(std::cos(a), std::sin(a), 0.3f * float(i - 2)) * radius, 0.3f * radius});
    }
    s.finalize();
    return s;
}

TEST(FloatRange, InsideEveryStructureTracesCorrectlyAtEveryScale) {
    // From the smallest supported extent (2^-32) to coordinates at the limit (2^38), at the
    // origin and far from it; triangles and spheres.
    struct Case {
        Vec3 center;
        float radius;
    };
    const Case cases[] = {{Vec3(0), 4 * kMinSceneExtent},
                          {Vec3(0), 1e-3f},
                          {Vec3(0.3f, -0.2f, 0.1f), 1.0f},
                          {Vec3(1e6f, 2e6f, -1e6f), 1.0f},
                          {Vec3(0), 1e11f},
                          {Vec3(2e11f, -2e11f, 1e11f), 5e10f}};
    for (const Case& c : cases) {
        const std::string what = "centre " + std::to_string(c.center.x) + ", radius " + std::to_string(c.radius);
        EXPECT_GT(expect_traced_correctly(sphere_of_triangles(c.center, c.radius), "triangles, " + what), 50u) << what;
        EXPECT_GT(expect_traced_correctly(spheres_at(c.center, c.radius), "spheres, " + what), 20u) << what;
    }
}

TEST(FloatRange, FlatScenesTraceCorrectly) {
    for (const float z : {0.0f, 5.0f, -1e4f}) {
        Scene s;
        s.name = "flat";
        const int n = 6;
        for (int j = 0; j <= n; ++j)
            for (int i = 0; i <= n; ++i) s.vertices.push_back({float(i) / n - 0.5f, float(j) / n - 0.5f, z});
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                const auto q = std::uint32_t(j * (n + 1) + i), q2 = q + std::uint32_t(n + 1);
                s.indices.insert(s.indices.end(), {q, q + 1, q2 + 1, q, q2 + 1, q2});
            }
        s.finalize();
        EXPECT_GT(expect_traced_correctly(s, "flat at z = " + std::to_string(z)), 50u);
    }
}

TEST(FloatRange, FarCamerasAtTheRayLimitTraceCorrectly) {
    // Scene coordinates of 1e11 seen from origins near 2^41: every product the intersectors
    // form stays far from overflow.
    Scene scene = sphere_of_triangles(Vec3(1e11f, 0, 0), 1e10f);
    scene.add_default_views_and_lights();
    const BuiltAccel embree = build_structure(parse_accel_spec("embree"), scene, {2, 0});
    const BuiltAccel brute = build_structure(parse_accel_spec("bruteforce"), scene, {2, 0});
    const auto tracer = [&](std::span<const Ray> r, std::span<Hit> h) { trace_closest_compact(*embree.accel, r, 2, h, nullptr); };
    std::vector<Ray> rays = record_workload(scene, tracer, {24, 0, 0, 0}).front().rays;
    for (Ray& r : rays) r.org = r.org - normalize(r.dir) * (0.9f * kMaxRayOrigin);
    check_rays_in_range(rays, "moved");
    const TraceableRays traceable = select_traceable(rays);
    std::vector<Hit> ref, want;
    trace_closest(*embree.accel, traceable, 2, ref, nullptr);
    trace_closest(*brute.accel, traceable, 2, want, nullptr);
    const ExactnessRule rule = ExactnessRule::for_scene(scene);
    std::size_t hits = 0;
    for (const char* spec : kStructures) {
        const BuiltAccel s = build_structure(parse_accel_spec(spec), scene, {2, 0});
        std::vector<Hit> got;
        trace_closest(*s.accel, traceable, 2, got, nullptr);
        for (std::size_t i = 0; i < got.size(); ++i) {
            EXPECT_NE(compare_closest(scene, rule, rays[i], got[i], ref[i]), Verdict::mismatch) << spec << " ray " << i;
            EXPECT_EQ(got[i].prim, want[i].prim) << spec << " ray " << i;
            EXPECT_EQ(std::bit_cast<std::uint32_t>(got[i].t), std::bit_cast<std::uint32_t>(want[i].t)) << spec;
            hits += got[i].found();
        }
    }
    EXPECT_GT(hits, 100u);
}

TEST(FloatRange, DirectionsWithSubnormalOrTinyComponentsTraceCorrectly) {
    // (1, 1e-40, 0): 1/d of the tiny component is infinite (or, for 1e-38, huge), and a walk
    // that steps along that axis computes inf - inf; the N-tree answered 10 % of these wrong.
    const Scene scene = sphere_of_triangles(Vec3(0.1f, 0.2f, 0.3f), 1.0f);
    const BuiltAccel embree = build_structure(parse_accel_spec("embree"), scene, {2, 0});
    const BuiltAccel brute = build_structure(parse_accel_spec("bruteforce"), scene, {2, 0});
    const float tiny[] = {1e-40f, -1e-40f, 1e-45f, 0.0f, -0.0f, 1e-38f, 1e-30f, 1e-13f};
    std::vector<Ray> rays;
    for (int i = 0; i < 4000; ++i) {
        const float a = float(i % 61) / 61.0f * 2.4f - 1.1f, b = float(i % 37) / 37.0f * 2.4f - 1.0f;
        Ray r;
        r.org = i % 3 == 0 ? Vec3(-2.0f, a, b) : Vec3(a, b, float(i % 7) * 0.3f - 0.9f);
        r.dir = i % 2 ? Vec3(1, tiny[i % 8], tiny[(i / 8) % 8]) : Vec3(tiny[(i / 3) % 8], -1, tiny[i % 8]);
        rays.push_back(r);
    }
    const TraceableRays traceable = select_traceable(rays);
    std::vector<Hit> ref, want;
    std::vector<std::uint8_t> want_occ;
    trace_closest(*embree.accel, traceable, 2, ref, nullptr);
    trace_closest(*brute.accel, traceable, 2, want, nullptr);
    trace_occluded(*brute.accel, traceable, 2, want_occ, nullptr);
    const ExactnessRule rule = ExactnessRule::for_scene(scene);
    std::size_t hits = 0;
    for (const char* spec : {"grid", "octree", "ntree:N=4,d=3", "linespace:N=4,d=3", "ntree:N=8,d=2"}) {
        const BuiltAccel s = build_structure(parse_accel_spec(spec), scene, {2, 0});
        std::vector<Hit> got;
        std::vector<std::uint8_t> occ;
        trace_closest(*s.accel, traceable, 2, got, nullptr);
        trace_occluded(*s.accel, traceable, 2, occ, nullptr);
        std::size_t differ = 0, mismatches = 0;
        for (std::size_t i = 0; i < got.size(); ++i) {
            differ += got[i].prim != want[i].prim ||
                      std::bit_cast<std::uint32_t>(got[i].t) != std::bit_cast<std::uint32_t>(want[i].t) ||
                      occ[i] != want_occ[i];
            mismatches += compare_closest(scene, rule, rays[i], got[i], ref[i]) == Verdict::mismatch;
            hits += got[i].found();
        }
        EXPECT_EQ(differ, 0u) << spec << " against the brute force";
        EXPECT_EQ(mismatches, 0u) << spec;
    }
    EXPECT_GT(hits, 5000u);
}

TEST(FloatRange, TheRecordedWorkloadIsTheMirrorWorkloadAtBothEnds) {
    // Triangles of edge 4e11 have a cross product whose float square overflows, those of edge
    // 2e-9 one whose square is subnormal: their normals, and with them the bounces and the
    // shadow rays, must still be those of the plane.
    for (const float half : {2e11f, 1e-9f, 1.0f}) {
        SCOPED_TRACE(half);
        Scene s;
        s.name = "square";
        s.vertices = {{-half, -half, 0}, {half, -half, 0}, {half, half, 0}, {-half, half, 0}};
        s.indices = {0, 1, 2, 0, 2, 3};
        s.finalize();
        s.add_default_views_and_lights();
        const BuiltAccel brute = build_structure(parse_accel_spec("bruteforce"), s, {2, 0});
        const auto tracer = [&](std::span<const Ray> r, std::span<Hit> h) { trace_closest_compact(*brute.accel, r, 2, h, nullptr); };
        const std::vector<RayBatch> batches = record_workload(s, tracer, {16, 1, 3, 0});
        ASSERT_EQ(batches.size(), 3u);
        std::vector<Hit> hits;
        trace_closest(*brute.accel, select_traceable(batches[0].rays), 2, hits, nullptr);
        std::vector<Vec3> mirrored;
        for (std::size_t i = 0; i < hits.size(); ++i)
            if (hits[i].found()) {
                const Vec3 d = normalize(batches[0].rays[i].dir);
                mirrored.push_back({d.x, d.y, -d.z});
            }
        ASSERT_GT(mirrored.size(), 50u);
        ASSERT_EQ(batches[1].rays.size(), mirrored.size());
        for (std::size_t i = 0; i < mirrored.size(); ++i) {
            const Vec3 d = batches[1].rays[i].dir;
            EXPECT_NEAR(d.x, mirrored[i].x, 1e-5f);
            EXPECT_NEAR(d.y, mirrored[i].y, 1e-5f);
            EXPECT_NEAR(d.z, mirrored[i].z, 1e-5f);
        }
        EXPECT_GT(batches[2].rays.size(), mirrored.size()) << "shadow rays towards the lights above the plane";
    }
}

TEST(FloatRange, TheLimitsAreWhatTheChecksUse) {
    EXPECT_TRUE(scene_box_in_range({Vec3(-kMaxSceneCoordinate), Vec3(kMaxSceneCoordinate)}));
    EXPECT_FALSE(scene_box_in_range({Vec3(0), Vec3(std::nextafter(kMaxSceneCoordinate, 1e38f))}));
    EXPECT_TRUE(scene_box_in_range({Vec3(1), Vec3(1)}));                               // a point
    EXPECT_TRUE(scene_box_in_range({Vec3(0), Vec3(kMinSceneExtent, 0, 0)}));             // a short line
    EXPECT_FALSE(scene_box_in_range({Vec3(0), Vec3(0.5f * kMinSceneExtent, 0, 0)}));
    const Ray ok{Vec3(kMaxRayOrigin), 0, {0, 0, kMaxRayDirection}};
    EXPECT_TRUE(ray_in_range(ok));
    EXPECT_FALSE(ray_in_range({Vec3(2 * kMaxRayOrigin, 0, 0), 0, {1, 0, 0}}));
    EXPECT_FALSE(ray_in_range({Vec3(0), 0, {0, 0, 2 * kMaxRayDirection}}));
    EXPECT_FALSE(ray_in_range({Vec3(0), 0, {0.5f * kMinRayDirection, 0, 0}}));
    EXPECT_TRUE(ray_in_range({Vec3(0), 0, {1, 1e-30f, 0}}));  // the largest component decides
}

// ---- from the command line -----------------------------------------------------------------

struct FloatRangeCli : ::testing::Test {
    static inline fs::path dir;
    static void SetUpTestSuite() {
        dir = fs::temp_directory_path() / ("lsb_float_range_" + std::to_string(::getpid()));
        fs::create_directories(dir);
    }
    static void TearDownTestSuite() {
        std::error_code ec;
        fs::remove_all(dir, ec);
    }
    /// A tetrahedron of size `scale` as an OBJ file.
    static std::string tetrahedron(const std::string& name, const std::string& scale) {
        const fs::path p = dir / (name + ".obj");
        std::ofstream(p) << "v 0 0 0\nv " << scale << " 0 0\nv 0 " << scale << " 0\nv 0 0 " << scale
                         << "\nf 1 2 3\nf 1 2 4\nf 1 3 4\nf 2 3 4\n";
        return p.string();
    }
    static lsb::testing::CliResult record(const std::string& scene, const std::string& out) {
        return lsb::testing::lsbench("record --scene " + scene + " --out " + (dir / out).string() + " --res 12 --bounces 2");
    }
};

TEST_F(FloatRangeCli, ScenesOutsideTheRangeAreRefusedWithTheLimit) {
    for (const char* scale : {"1e12", "1e15", "1e20", "1e30", "3e38"}) {
        const std::string file = tetrahedron(std::string("huge") + scale, scale);
        SCOPED_TRACE(file);
        const lsb::testing::CliResult r = record(file, "out");
        lsb::testing::expect_input_error(r, "2^38");
        lsb::testing::expect_input_error(r, file);
        EXPECT_NE(r.err.find("outside the supported range"), std::string::npos) << r.err;
        EXPECT_FALSE(fs::exists(dir / "out" / "primary.rays"));
    }
    const std::string tiny = tetrahedron("tiny", "1e-20");
    lsb::testing::expect_input_error(record(tiny, "out"), "2^-32");
    // The same rule for PLY (and every other way into a scene: Scene::finalize holds it).
    const fs::path ply = dir / "huge.ply";
    std::ofstream(ply) << "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                          "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                          "0 0 0\n1e15 0 0\n0 1e15 0\n3 0 1 2\n";
    lsb::testing::expect_input_error(record(ply.string(), "out"), "2^38");
}

TEST_F(FloatRangeCli, ScenesInsideTheRangeRecordAndVerify) {
    // At both ends of the range, and bounds that are a line or a point (nothing can be hit).
    const fs::path line = dir / "line.obj", point = dir / "point.obj";
    std::ofstream(line) << "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n";
    std::ofstream(point) << "v 1 1 1\nv 1 1 1\nv 1 1 1\nf 1 2 3\n";
    for (const std::string& file : {tetrahedron("big", "2.5e11"), tetrahedron("small", "1e-9"), line.string(), point.string()}) {
        SCOPED_TRACE(file);
        const lsb::testing::CliResult rec = record(file, "rays_" + fs::path(file).stem().string());
        ASSERT_EQ(rec.status, 0) << rec.err;
        const lsb::testing::CliResult v = lsb::testing::lsbench(
            "verify --scene " + file + " --rays " + (dir / ("rays_" + fs::path(file).stem().string())).string() +
            " --accel bruteforce --accel grid --accel octree --accel ntree:N=4,d=2 --accel linespace:N=4,d=2");
        EXPECT_EQ(v.status, 0) << v.out << v.err;  // 1 on any mismatch against Embree
        EXPECT_NE(v.out.find("verify linespace:N=4,d=2 shadow:"), std::string::npos) << v.out;
    }
}

TEST_F(FloatRangeCli, RaysOutsideTheRangeAreRefusedWithTheLimit) {
    const std::string file = tetrahedron("unit", "1");
    const Scene scene = load_scene(file);
    auto batch_with = [&](const std::string& name, const Ray& bad) {
        const fs::path folder = dir / name;
        fs::create_directories(folder);
        RayBatch b;
        b.kind = BatchKind::primary;
        b.scene_hash = scene.hash;
        b.rays = {{Vec3(0.2f, 0.2f, 5), 0, {0, 0, -1}}, bad};
        write_batch(batch_path(folder.string(), b.kind), b);
        return lsb::testing::lsbench("verify --scene " + file + " --rays " + folder.string() + " --accel grid");
    };
    lsb::testing::expect_input_error(batch_with("far", {Vec3(1e13f, 0, 0), 0, {-1, 0, 0}}), "2^41");
    lsb::testing::expect_input_error(batch_with("far", {Vec3(1e13f, 0, 0), 0, {-1, 0, 0}}), "ray 1");
    lsb::testing::expect_input_error(batch_with("slow", {Vec3(0.2f, 0.2f, 5), 0, {0, 0, -1e-30f}}), "2^-20");
    lsb::testing::expect_input_error(batch_with("fast", {Vec3(0.2f, 0.2f, 5), 0, {0, 0, -1e30f}}), "2^20");
    // An untraceable ray (NaN, zero direction) stays what it was: a miss, counted.
    const lsb::testing::CliResult nan = batch_with("nan", {Vec3(NAN, 0, 0), 0, {0, 0, -1}});
    EXPECT_EQ(nan.status, 0) << nan.err;
}

}  // namespace
