// lsbench calibrate: the unit cost of each part of a walk on this machine (harness/cost_model.h),
// from the generated workloads of harness/calibration_workloads.h, checked, counted and timed
// in interleaved rounds on one thread, then a non-negative least-squares fit of their times.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "core/error.h"
#include "harness/batch_set.h"
#include "harness/calibration_workloads.h"
#include "harness/commands/commands.h"
#include "harness/cost_model.h"
#include "harness/registry.h"
#include "harness/results_csv.h"
#include "harness/trace.h"
#include "harness/trace_timer.h"

namespace lsb {
namespace {

/// A workload ready to time: its structure built, its rays as a batch.
struct ReadyWorkload {
    const CalibrationWorkload* workload;
    std::unique_ptr<Accel> accel;
    LoadedBatch batch;
    PartCounts counts{};
    double ns = 0;  ///< measured per ray (median round)
};

/// Bit for bit against the brute force on (up to) the first 512 rays: the calibration times
/// only walks that answer right.
void check_against_bruteforce(const Scene& scene, const ReadyWorkload& r) {
    auto truth = make_accel(parse_accel_spec("bruteforce"));
    truth->build(scene, {});
    RayBatch first = r.batch.batch;
    first.rays.resize(std::min<std::size_t>(512, first.rays.size()));
    if (const std::uint64_t n = answer_differences(*truth, *r.accel, loaded_batch(std::move(first)), 1))
        throw std::runtime_error("calibration workload '" + r.workload->name + "': " + std::to_string(n) +
                                 " rays differ from the brute force");
}

std::vector<ReadyWorkload> prepare(const std::vector<Scene>& scenes, const std::vector<CalibrationWorkload>& workloads) {
    std::vector<ReadyWorkload> ready;
    for (const CalibrationWorkload& w : workloads) {
        ReadyWorkload r{&w, make_accel(parse_accel_spec(w.accel)), {}};
        r.accel->build(scenes[std::size_t(w.scene)], {});
        RayBatch batch;
        batch.kind = w.any_hit ? BatchKind::shadow : BatchKind::primary;
        batch.rays = w.rays;
        r.batch = loaded_batch(std::move(batch));
        check_against_bruteforce(scenes[std::size_t(w.scene)], r);
        r.counts = part_counts(count_trace(*r.accel, r.batch.traceable.rays, r.batch.batch.kind, 1),
                               double(r.batch.traceable.rays.size()), r.batch.coherence);
        fmt::print(stderr, "calibrate: {} ready ({}, {} rays)\n", w.name, r.accel->spec(), r.batch.traceable.rays.size());
        ready.push_back(std::move(r));
    }
    return ready;
}

void time_workloads(std::vector<ReadyWorkload>& ready, const CalibrateOptions& o) {
    TimingSettings settings{1, o.repetitions, o.min_time_s};
    settings.interleave = true;
    check_timing_settings(settings);
    TraceTimer timer(settings);
    std::vector<TimedTrace> traces;
    for (const ReadyWorkload& r : ready)
        traces.push_back({"calibrate/" + r.workload->name, r.accel.get(), &r.batch, 1, -1, {}});
    const std::vector<std::optional<Throughput>> times = timer.time(traces);
    for (std::size_t i = 0; i < ready.size(); ++i) ready[i].ns = 1000.0 / times[i]->median;
}

/// Prints each workload's measured time beside the fit's, and beside a fit made without it
/// (leave one out: how well the model predicts a walk it was not fitted on).
void print_fit(const std::vector<ReadyWorkload>& ready, const Calibration& cal) {
    fmt::print("{:<36} {:>10} {:>10} {:>8} {:>13}", "workload", "ns/ray", "fitted", "error", "left out err");
    for (int p = 1; p < kParts; ++p) fmt::print(" {:>8.8}", kPartNames[p]);
    fmt::print("   (counts per ray)\n");
    for (std::size_t i = 0; i < ready.size(); ++i) {
        std::vector<PartCounts> counts;
        std::vector<double> ns;
        for (std::size_t j = 0; j < ready.size(); ++j)
            if (j != i) counts.push_back(ready[j].counts), ns.push_back(ready[j].ns);
        Calibration loo;
        loo.ns = fit_unit_costs(counts, ns);
        const double fitted = predicted_ns(cal, ready[i].counts), left_out = predicted_ns(loo, ready[i].counts);
        fmt::print("{:<36} {:>10.1f} {:>10.1f} {:>+7.1f}% {:>+12.1f}%", ready[i].workload->name, ready[i].ns, fitted,
                   100.0 * (fitted / ready[i].ns - 1.0), 100.0 * (left_out / ready[i].ns - 1.0));
        for (int p = 1; p < kParts; ++p) fmt::print(" {:>8.2f}", ready[i].counts[p]);
        fmt::print("\n");
    }
    fmt::print("\n{:<10} {:>10}  {}\n", "part", "ns", "meaning");
    for (int p = 0; p < kParts; ++p) fmt::print("{:<10} {:>10.3f}  {}\n", kPartNames[p], cal.ns[p], kPartMeanings[p]);
}

}  // namespace

int run_calibrate(const CalibrateOptions& o) {
    if (o.out.empty()) throw InputError("calibrate needs --out FILE");
    check_timing_settings({1, o.repetitions, o.min_time_s});
    const std::vector<Scene> scenes = calibration_scenes();
    const std::vector<CalibrationWorkload> workloads = calibration_workloads();
    std::vector<ReadyWorkload> ready = prepare(scenes, workloads);
    time_workloads(ready, o);
    std::vector<PartCounts> counts;
    std::vector<double> ns;
    for (const ReadyWorkload& r : ready) counts.push_back(r.counts), ns.push_back(r.ns);
    const RunContext context = RunContext::current();
    const Calibration cal{fit_unit_costs(counts, ns), context.git_sha, context.cpu, context.date, 1};
    write_calibration(o.out, cal);
    fmt::print("calibrate: {} workloads, 1 thread, {} rounds of at least {} s; unit costs in {}\n", ready.size(),
               o.repetitions, o.min_time_s, o.out);
    print_fit(ready, cal);
    return 0;
}

}  // namespace lsb
