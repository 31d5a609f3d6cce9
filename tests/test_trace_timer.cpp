// harness/trace_timer.h: the timed pass's settings are checked, its benchmark names are
// scene/structure/batch, and a timer returns one throughput per trace (none for a batch without
// traceable rays) with as many rounds as repetitions, in order. Rates are only checked to be
// positive: this is no measurement.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "baselines/bruteforce_accel.h"
#include "core/error.h"
#include "harness/registry.h"
#include "harness/trace_timer.h"
#include "tests/support/temp_files.h"
#include "tests/support/test_scenes.h"

namespace lsb {
namespace {

using namespace lsb::testing;

TEST(TraceTimer, RefusesSettingsOutOfRange) {
    EXPECT_NO_THROW(check_timing_settings(TimingSettings{}));
    const auto refused = [](auto change) {
        TimingSettings s;
        change(s);
        EXPECT_THROW(check_timing_settings(s), InputError);
    };
    refused([](TimingSettings& s) { s.repetitions = 0; });
    refused([](TimingSettings& s) { s.repetitions = 1001; });
    refused([](TimingSettings& s) { s.min_time_s = 0; });
    refused([](TimingSettings& s) { s.min_time_s = -1; });
    refused([](TimingSettings& s) { s.threads = -1; });
    refused([](TimingSettings& s) { s.until_ci = 1.0; });
    refused([](TimingSettings& s) { s.until_ci = -0.1; });
    refused([](TimingSettings& s) { s.until_ci = 0.03, s.repetitions = 5, s.max_repetitions = 4; });
    TimingSettings capped;
    capped.until_ci = 0.03, capped.repetitions = 5, capped.max_repetitions = 5;
    EXPECT_NO_THROW(check_timing_settings(capped));
    EXPECT_THROW(TraceTimer{TimingSettings{.repetitions = 0}}, InputError) << "the timer checks its settings";
}

TEST(TraceTimer, NamesABenchmarkBySceneCanonicalStructureAndBatch) {
    EXPECT_EQ(benchmark_name("bunny", parse_accel_spec("linespace:d=3,N=9"), bounce_kind(1)),
              "bunny/" + parse_accel_spec("linespace:N=9,d=3").canonical() + "/bounce1");
    EXPECT_EQ(benchmark_name("bunny", parse_accel_spec("embree"), BatchKind::shadow, RayOrder::sorted),
              "bunny/embree/shadow/sorted");
}

TEST(TraceTimer, ReturnsARateForEveryRepetitionOfEveryTraceInOrder) {
    const Scene scene = finalized(triangle_soup(3, 60, 0.2f), "soup");
    auto accel = make_bruteforce_accel();
    accel->build(scene, {});
    RayBatch some, none;
    some.kind = BatchKind::primary;
    some.rays = random_rays(9, 300);
    none.kind = BatchKind::shadow;
    none.rays = {Ray{Vec3(0.0f), 0.0f, Vec3(0.0f), 1.0f}};  // a zero direction: untraceable
    const LoadedBatch with_rays = loaded_batch(some), without = loaded_batch(none);
    ASSERT_GT(with_rays.traceable.rays.size(), 0u);
    ASSERT_EQ(without.traceable.rays.size(), 0u);
    for (bool interleave : {false, true}) {
        TimingSettings settings;
        settings.threads = 1, settings.repetitions = 3, settings.min_time_s = 0.001, settings.interleave = interleave;
        TempDir dir("lsb_test_trace_timer");
        TraceTimer timer(settings, dir.file("timer.json"));
        std::vector<TimedTrace> traces(3);
        traces[0].name = "soup/bruteforce/primary", traces[0].batch = &with_rays;
        traces[1].name = "soup/bruteforce/shadow", traces[1].batch = &without;
        traces[2].name = "soup/bruteforce/primary-again", traces[2].batch = &with_rays;
        for (TimedTrace& t : traces) t.accel = accel.get();
        const std::vector<std::optional<Throughput>> out = timer.time(traces);
        ASSERT_EQ(out.size(), 3u) << "interleave " << interleave;
        EXPECT_FALSE(out[1]) << "a batch without traceable rays has no rate";
        for (int i : {0, 2}) {
            ASSERT_TRUE(out[std::size_t(i)]) << i;
            const Throughput& t = *out[std::size_t(i)];
            EXPECT_EQ(t.repetitions, 3);
            ASSERT_EQ(t.rounds.size(), 3u);
            for (double r : t.rounds) EXPECT_GT(r, 0.0);
            EXPECT_GT(t.mrays_per_s, 0.0);
            EXPECT_LE(t.min, t.median);
            EXPECT_LE(t.median, t.max);
            EXPECT_TRUE(t.stddev) << "three repetitions have a standard deviation";
        }
    }
}

}  // namespace
}  // namespace lsb
