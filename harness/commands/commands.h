#pragma once
/// lsbench's subcommands (HARNESS.md, "Commands"). Each returns the process exit status;
/// bad input throws InputError, which lsbench_main() (cli.h) turns into a one-line error and
/// status 2.
#include <cstdint>
#include <string>
#include <vector>

#include "core/accel.h"
#include "rays/recorder.h"

namespace lsb {

struct RecordOptions {
    std::string scene, out;
    int resolution = 512, bounces = 10, lights = 3, view = 0, threads = 0;
    std::string tracer = "embree";  ///< the structure that traces while recording
    std::string workload = "paper";
    int diffuse_bounces = 3, ao_rays = 4;
    float ao_distance = 0.1f;
    std::uint32_t seed = 1;
};
/// The recording of the options, checked (InputError naming the flag and its range).
RecordConfig record_config(const RecordOptions& o);
int run_record(const RecordOptions& o);
/// The core of 'lsbench record' on a loaded scene, shared with 'lsbench sweep': checks the
/// view and lights against the scene, records with `tracer` (built over the scene), replaces
/// the batches in folder `out` (created) and returns them. Throws InputError.
std::vector<RayBatch> record_into(const Scene& scene, const Accel& tracer, const RecordConfig& config,
                                  const std::string& out, int threads);

struct VerifyOptions {
    std::string scene, rays, csv;
    std::vector<std::string> accels;
    std::vector<std::string> batches;  ///< empty: every batch in the folder
    int threads = 0;
    float relative_tolerance = 1e-5f;
    std::uint64_t memory_budget_bytes = 0;  ///< 0: the default budget
};
int run_verify(const VerifyOptions& o);

struct TraceOptions {
    std::string scene, rays, accel, out;
    std::vector<std::string> batches;  ///< empty: every batch in the folder
    int threads = 0;
    std::uint64_t memory_budget_bytes = 0;  ///< 0: the default budget
};
int run_trace(const TraceOptions& o);

struct CheckOptions {
    std::string scene, rays, hits, csv;
    std::vector<std::string> batches;  ///< empty: every batch in the ray folder
    int threads = 0;
    float relative_tolerance = 1e-5f;
};
int run_check(const CheckOptions& o);

struct BenchOptions {
    std::string scene, rays, csv, json;
    std::vector<std::string> accels;
    std::vector<std::string> batches;
    std::string order = "recorded";  ///< recorded, sorted or tile8 (harness/ray_order.h)
    bool cold = false;               ///< flush the caches before every chunk (harness/cache_state.h)
    int threads = 0;
    int repetitions = 3;
    double min_time_s = 0.5;
    std::uint64_t memory_budget_bytes = 0;
};
int run_bench(const BenchOptions& o);

struct SweepOptions {
    std::string plan, out;
    bool resume = false;
    int threads = 0;
    /// 9 rounds of >= 0.1 s: on a noisy 2-core VM short rounds, many of them, give narrower paired
    /// intervals per second than long ones (scripts/lsb noise-study, results/noise/).
    int repetitions = 9;
    double min_time_s = 0.1;
    float relative_tolerance = 1e-5f;
    std::uint64_t memory_budget_bytes = 0;  ///< 0: the default budget; a plan row may set its own
    std::string shard;                      ///< "K/N": every N-th plan row from the K-th; empty: all
    double until_ci = 0;                    ///< TimingSettings::until_ci
    int max_repetitions = 30;               ///< its cap
    std::string ci_pairs = "params";        ///< which rows until_ci pairs: "params" (same params) or "all"
    std::string json;                       ///< also write Google Benchmark's JSON here (HARNESS.md, "Comparison CSV")
    std::string order = "recorded";         ///< the ray order of rows whose plan gives none (harness/ray_order.h)
};
int run_sweep(const SweepOptions& o);

struct StatsOptions {
    std::string scene;
    std::vector<std::string> accels;
    int threads = 0;
    std::uint64_t memory_budget_bytes = 0;
};
/// Builds each structure and prints its build time, its memory by part and its shape.
int run_stats(const StatsOptions& o);

struct StructuresOptions {
    bool json = false;
};
/// Prints every registered structure with its keys, defaults and canonical naming (--json: as JSON).
int run_structures(const StructuresOptions& o);

struct UpdateOptions {
    std::string scene, rays, csv;
    std::vector<std::string> accels;
    std::vector<std::string> batches;
    double move_fraction = 0.01;  ///< of the primitives, in (0, 1]
    std::string motion = "band";  ///< harness/scene_motion.h: band, random, rotate, scale
    int steps = 4;
    int threads = 0;
    int repetitions = 5;
    double min_time_s = 0.5;
    float relative_tolerance = 1e-5f;
    std::uint64_t memory_budget_bytes = 0;
};
/// Moves a band of the scene step by step, updates the structures in place, checks them
/// against Embree and their own rebuild, and times update against rebuild (scene_motion.h).
int run_update(const UpdateOptions& o);

struct CalibrateOptions {
    std::string out;
    int repetitions = 9;
    double min_time_s = 0.1;
};
/// Times the generated workloads of harness/calibration_workloads.h on one thread and writes
/// the unit cost of each part of a walk (harness/cost_model.h) to `out`.
int run_calibrate(const CalibrateOptions& o);

struct ExplainOptions {
    std::string results, calibration, csv;
    std::string what_if{};  ///< "PART=F,...": also price every row with those unit costs scaled
};
/// Prices every 1-thread row of a comparison CSV with a calibration, beside its measured time.
int run_explain(const ExplainOptions& o);

struct RenderOptions {
    std::string scene, accel = "embree", out, heatmap;  ///< heatmap: "", "nodes" or "prims"
    int resolution = 512, view = 0, threads = 0;
};
int run_render(const RenderOptions& o);

}  // namespace lsb
