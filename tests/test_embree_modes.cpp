// Embree's query modes (embree:mode=...): every packet width the pinned ISA has and the stream
// mode give exactly the single-ray mode's answers (same primitive, same t bits, same occluded
// flag) on recorded batches, short last packets included; a width the ISA lacks is a one-line
// input error; every Embree row records its build settings in accel_settings.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "baselines/embree_accel.h"
#include "baselines/embree_queries.h"
#include "harness/commands/commands.h"
#include "harness/registry.h"
#include "harness/trace.h"
#include "io/scene_loader.h"
#include "rays/recorder.h"
#include "tests/support/bit_exact.h"
#include "tests/support/lsbench_process.h"
#include "tests/support/results_rows.h"
#include "tests/support/temp_files.h"

using namespace lsb;
using namespace lsb::testing;

namespace {

/// The modes to compare with single: packet4 and stream everywhere, packet8 where the pinned
/// ISA has 8-wide kernels (avx2).
std::vector<std::string> compared_modes() {
    std::vector<std::string> modes = {"packet4"};
    if (embree_isa() == "avx2") modes.push_back("packet8");
    modes.push_back("stream");
    return modes;
}

std::unique_ptr<Accel> built_embree(const std::string& spec, const Scene& scene) {
    auto accel = make_accel(parse_accel_spec(spec));
    build_accel(*accel, scene, {2, 0});
    return accel;
}

/// Closest and any hit of every ray of the batch through the trace loop (256-ray chunks, the
/// batch kind's coherence), in batch order.
Answers trace_batch(const Accel& accel, const RayBatch& batch) {
    const TraceableRays rays = select_traceable(batch.rays);
    Answers out;
    trace_closest(accel, rays, 2, out.hits, nullptr, coherence_of(batch.kind));
    trace_occluded(accel, rays, 2, out.occluded, nullptr, coherence_of(batch.kind));
    return out;
}

/// The first traceable rays of a batch, as many as leave a last packet of 5 rays (short at every width).
std::vector<Ray> short_last_packet(const RayBatch& batch) {
    std::vector<Ray> rays;
    for (const Ray& r : batch.rays)
        if (is_traceable(r)) rays.push_back(r);
    const std::size_t n = rays.size() < 21 ? rays.size() : (rays.size() - 5) / 16 * 16 + 5;
    rays.resize(n);
    return rays;
}

/// `got` against `want` per ray: the same primitive and occluded flag, t within `max_dt`
/// (0: bit for bit). Returns how many rays differ beyond that.
int expect_same_answers(const Answers& want, const Answers& got, std::span<const Ray> rays, float max_dt,
                        const std::string& label) {
    if (max_dt == 0) return expect_bit_exact(want, got, rays, label);
    int differ = 0;
    for (std::size_t i = 0; i < rays.size(); ++i) {
        const Hit &w = want.hits[i], &g = got.hits[i];
        const bool same_hit = w.prim == g.prim && (!w.found() || std::abs(w.t - g.t) <= max_dt);
        if (same_hit && want.occluded[i] == got.occluded[i]) continue;
        if (++differ <= 5)
            ADD_FAILURE() << label << ", ray " << i << " " << describe(rays[i]) << ": got prim " << g.prim << " t "
                          << g.t << " occluded " << int(got.occluded[i]) << ", single prim " << w.prim << " t " << w.t
                          << " occluded " << int(want.occluded[i]);
    }
    return differ;
}

/// Every compared mode against single on the recorded batches of a scene: bit for bit with
/// `exact`, else t within 1e-6 of the scene's diagonal (a tenth of verify's default tolerance).
void expect_modes_match_single(const std::string& scene_name, bool exact) {
    const Scene scene = load_scene(scene_name);
    const float max_dt = exact ? 0.0f : 1e-6f * scene.bounds.diagonal();
    const auto single = built_embree("embree", scene);
    const auto trace = [&](std::span<const Ray> r, std::span<Hit> h) {
        trace_closest_compact(*single, r, 2, h, nullptr);
    };
    const std::vector<RayBatch> batches = record_workload(scene, trace, {32, 2, 3, 0});
    ASSERT_EQ(batches.size(), 4u);  // primary, bounce1, bounce2, shadow
    std::vector<std::string> specs = {"embree:coherent=1"};  // each mode, and each told the coherence
    for (const std::string& mode : compared_modes())
        for (const char* coherent : {"", ",coherent=1"}) specs.push_back("embree:mode=" + mode + coherent);
    for (const std::string& spec : specs) {
        const auto accel = built_embree(spec, scene);
        for (const RayBatch& b : batches) {
            const std::string label = scene_name + " " + spec + " " + batch_name(b.kind);
            const Answers want = trace_batch(*single, b);
            EXPECT_EQ(expect_same_answers(want, trace_batch(*accel, b), b.rays, max_dt, label), 0);
            // Called directly (no trace loop, no coherence hint) on a span whose last packet is short.
            const std::vector<Ray> rays = short_last_packet(b);
            EXPECT_EQ(expect_same_answers(trace_answers(*single, rays), trace_answers(*accel, rays), rays, max_dt,
                                          label + " short last packet"),
                      0);
            if (b.kind == BatchKind::primary) {
                EXPECT_GT(hit_count(want), 100) << label << ": must hit something";
            }
        }
    }
}


/// baselines/embree_queries.h's shared pieces: Embree's ids become the scene's (triangles mapped
/// past the degenerate ones left out, spheres after them), a ray is handed over field by field,
/// and an occluded ray is the one whose tfar Embree set to -inf.
TEST(EmbreeQueries, IdsRaysAndTheOcclusionMarkAreTranslatedBothWays) {
    EmbreeIds ids;
    ids.triangle_geom = 0;
    ids.sphere_base = 10;
    EXPECT_EQ(ids.hit(2.0f, 0, 3).prim, 3u) << "no map: the same triangle";
    ids.triangle_map = {0, 2, 5};
    EXPECT_EQ(ids.hit(2.0f, 0, 2).prim, 5u);
    EXPECT_EQ(ids.hit(2.0f, 0, 2).t, 2.0f);
    EXPECT_EQ(ids.hit(1.5f, 1, 4).prim, 14u) << "a sphere: after the triangles";
    EXPECT_FALSE(ids.hit(1.0f, RTC_INVALID_GEOMETRY_ID, 0).found());
    const Ray src{Vec3(1, 2, 3), 0.25f, Vec3(-4, 5, -6), 7.5f};
    RTCRay r;
    set_embree_ray(src, r);
    EXPECT_EQ(Vec3(r.org_x, r.org_y, r.org_z), src.org);
    EXPECT_EQ(Vec3(r.dir_x, r.dir_y, r.dir_z), src.dir);
    EXPECT_EQ(r.tnear, src.tnear);
    EXPECT_EQ(r.tfar, src.tfar);
    EXPECT_EQ(r.mask, 0xffffffffu);
    EXPECT_TRUE(embree_occluded(-std::numeric_limits<float>::infinity()));
    EXPECT_FALSE(embree_occluded(src.tfar));
}

}  // namespace

TEST(EmbreeModes, EveryModeAnswersAsSingleBitForBitOnTriangles) { expect_modes_match_single("bunny", true); }

// Embree's own sphere tests differ by mode in the last bits of t: the single-ray one takes
// 1/|d|^2 from a horizontal SSE dot product, the packet one (which the stream mode runs too)
// from a lane-wise one with fused multiply-adds (DESIGN.md, "Embree's query modes"). The
// primitive and the occluded flag must still be the same on every ray.
TEST(EmbreeModes, EveryModeAnswersAsSingleOnSpheresToTheLastBitsOfT) {
    expect_modes_match_single("sphereflake:2", false);
}

TEST(EmbreeModes, CanonicalNamesLeaveOutTheSingleMode) {
    EXPECT_EQ(parse_accel_spec("embree").canonical(), "embree");
    EXPECT_EQ(parse_accel_spec("embree:mode=single").canonical(), "embree");
    EXPECT_EQ(parse_accel_spec("embree:mode=packet8").canonical(), "embree:mode=packet8");
    EXPECT_EQ(parse_accel_spec("embree:mode=stream").canonical(), "embree:mode=stream");
    EXPECT_EQ(make_accel(parse_accel_spec("embree:mode=packet4"))->spec(), "embree:mode=packet4");
    EXPECT_EQ(make_accel(parse_accel_spec("embree"))->spec(), "embree");
    EXPECT_EQ(parse_accel_spec("embree:coherent=1").canonical(), "embree:coherent=1");
    EXPECT_EQ(make_accel(parse_accel_spec("embree:coherent=1"))->spec(), "embree:coherent=1");
    EXPECT_EQ(make_accel(parse_accel_spec("embree:mode=packet4,coherent=1"))->spec(), "embree:mode=packet4,coherent=1");
    EXPECT_EQ(make_accel(parse_accel_spec("embree:refit=1,coherent=1"))->spec(), "embree:refit=1,coherent=1");
}

TEST(EmbreeModes, ACoherentContextIsInTheSettings) {
    const Scene scene = load_scene("sphereflake:1");
    const auto plain = built_embree("embree:mode=packet4", scene);
    const auto told = built_embree("embree:mode=packet4,coherent=1", scene);
    EXPECT_EQ(plain->settings().find("context="), std::string::npos) << plain->settings();
    EXPECT_NE(told->settings().find(",context=coherence"), std::string::npos) << told->settings();
}

TEST(EmbreeModes, SettingsNameEmbreesIsaQualityFlagsThreadsAndVersion) {
    const Scene scene = load_scene("sphereflake:1");
    const auto accel = make_accel(parse_accel_spec("embree:mode=stream"));
    build_accel(*accel, scene, {1, 0});
    const std::string settings = accel->settings();
    EXPECT_EQ(settings.rfind("isa=" + embree_isa() + ",quality=medium,flags=robust,threads=1,version=3.", 0), 0u)
        << settings;
    // The in-house structures name what they derived at build time.
    const auto grid = make_accel(parse_accel_spec("grid:res=5"));
    build_accel(*grid, scene, {1, 0});
    EXPECT_EQ(grid->settings(), "cells=5x5x5");
    const auto table = make_accel(parse_accel_spec("linespace:N=4,d=2,leaf=2,mode=table,M=3"));
    build_accel(*table, scene, {1, 0});
    EXPECT_EQ(table->settings(), "M=3");
    EXPECT_EQ(make_accel(parse_accel_spec("bruteforce"))->settings(), "");
}

struct EmbreeModesCli : ::testing::Test {
    static inline std::unique_ptr<TempDir> temp;
    static void SetUpTestSuite() {
        temp = std::make_unique<TempDir>("lsb_embree_modes");
        const CliResult r = lsbench("record --scene sphereflake:2 --out " + rays() + " --res 16 --bounces 1");
        ASSERT_EQ(r.status, 0) << r.err;
    }
    static void TearDownTestSuite() { temp.reset(); }
    static std::string rays() { return temp->file("sf2"); }
};

TEST_F(EmbreeModesCli, AWidthThePinnedIsaLacksIsOneLineExitTwo) {
    // 16-wide packets have kernels only at avx512, above the ISA Embree is pinned to.
    for (const char* command : {"verify", "bench"}) {
        const CliResult r =
            lsbench(std::string(command) + " --scene sphereflake:2 --rays " + rays() + " --accel embree:mode=packet16");
        expect_input_error(r, "mode=packet16 is not native at the pinned ISA " + embree_isa());
        const std::string accepted =
            embree_isa() == "avx2" ? "mode=single|packet4|packet8|stream" : "mode=single|packet4|stream";
        EXPECT_NE(r.err.find("accepted here: " + accepted), std::string::npos) << r.err;
    }
}

TEST_F(EmbreeModesCli, VerifyBenchAndSweepRunAPacketMode) {
    const std::string mode = embree_isa() == "avx2" ? "packet8" : "packet4";  // the widest native
    const CliResult v = lsbench("verify --scene sphereflake:2 --rays " + rays() + " --accel embree:mode=" + mode);
    ASSERT_EQ(v.status, 0) << v.err;
    EXPECT_NE(v.out.find("verify embree:mode=" + mode + " shadow: "), std::string::npos) << v.out;
    EXPECT_NE(v.out.find(" 0 mismatches"), std::string::npos) << v.out;

    const std::string csv = temp->file("bench.csv");
    const CliResult b = lsbench("bench --scene sphereflake:2 --rays " + rays() +
                                " --accel embree --accel embree:mode=" + mode + " --accel bruteforce --repetitions 1 "
                                "--min-time 0.01 --threads 1 --batch primary --csv " + csv);
    ASSERT_EQ(b.status, 0) << b.err;
    const std::vector<CsvRow> rows = read_rows(csv);
    ASSERT_EQ(rows.size(), 3u);
    EXPECT_EQ(rows[0].at("params"), "") << "the single mode keeps the name 'embree'";
    EXPECT_EQ(rows[1].at("params"), "mode=" + mode);
    for (std::size_t i = 0; i < 2; ++i) {
        const std::string& settings = rows[i].at("accel_settings");
        EXPECT_EQ(settings.rfind("isa=" + embree_isa() + ",quality=medium,flags=robust,threads=1,", 0), 0u) << settings;
        EXPECT_EQ(settings.substr(settings.rfind(',') + 1), "fp=ftz+daz") << "every row traced with FTZ and DAZ";
    }
    EXPECT_EQ(rows[2].at("accel_settings"), "fp=ftz+daz") << "bruteforce: nothing beyond its (empty) params but the FP state";

    const std::string plan = write_file(temp->path() / "plan.csv", "scene,accel,batches,res,bounces,view\n"
                                                                   "sphereflake:2,embree:mode=" + mode +
                                                                       ",primary;shadow,16,1,0\n");
    const CliResult s = lsbench("sweep --plan " + plan + " --out " + temp->file("sweep") +
                                " --repetitions 1 --min-time 0.01 --threads 1");
    ASSERT_EQ(s.status, 0) << s.err;
    const std::vector<CsvRow> swept = read_rows(temp->path() / "sweep" / "results.csv");
    ASSERT_EQ(swept.size(), 2u);
    for (const CsvRow& r : swept) {
        EXPECT_EQ(r.at("structure"), "embree");
        EXPECT_EQ(r.at("params"), "mode=" + mode);
        EXPECT_EQ(r.at("status"), "ok");
        EXPECT_EQ(r.at("mismatches"), "0");
        EXPECT_FALSE(r.at("accel_settings").empty());
    }
}
