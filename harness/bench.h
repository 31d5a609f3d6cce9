#pragma once
/// The measuring core of 'lsbench bench' and 'lsbench sweep'. Google Benchmark times the
/// shared trace loop over a recorded batch with counters off (the timed pass); a separate,
/// untimed pass counts node visits, primitive tests and line-space lookups.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "harness/built_accel.h"
#include "harness/ray_order.h"
#include "harness/results_csv.h"
#include "harness/trace.h"
#include "rays/batch_file.h"

namespace lsb {

/// A batch as every structure gets it: read once, its traceable rays selected (and put in
/// order) once.
struct LoadedBatch {
    RayBatch batch;
    TraceableRays traceable;              ///< in `order`; traceable.index maps back to batch order
    RayOrder order = RayOrder::recorded;
    double coherence = 0;  ///< batch_coherence of its rays
};
/// A batch as it is traced: its traceable rays selected, its coherence measured.
LoadedBatch loaded_batch(RayBatch batch);
/// Reads the batches `kinds` of a ray folder, checked against the scene hash.
std::vector<LoadedBatch> load_batches(const std::string& dir, const std::vector<BatchKind>& kinds,
                                      std::uint64_t scene_hash);

/// Puts the traceable rays of `batch` in `order` (sorted: by octant and origin over `bounds`,
/// the scene's), the same for every structure that traces it.
void put_in_order(LoadedBatch& batch, RayOrder order, const Aabb& bounds);

struct TimingSettings {
    int threads = 0;
    int repetitions = 3;
    double min_time_s = 0.5;
    /// Repetitions of the traces of one time() call in rounds (A B C A B C ...) instead of
    /// one trace's repetitions after another, so that compared traces share the machine's
    /// state over the whole measurement.
    bool interleave = false;
};
/// Throws InputError for repetitions < 1, min_time_s <= 0 or threads < 0.
void check_timing_settings(const TimingSettings& settings);

/// The rate over the timed repetitions: mean and sample standard deviation.
struct Throughput {
    double mrays_per_s = 0;
    std::optional<double> stddev;  ///< empty with a single repetition
    double median = 0, min = 0, max = 0;
    int repetitions = 0;
};

/// One Google Benchmark: a structure tracing the traceable rays of one batch.
struct TimedTrace {
    std::string name;  ///< scene/structure/batch[/sorted], e.g. "bunny/linespace:N=9,d=3/bounce1"
    const Accel* accel = nullptr;
    const LoadedBatch* batch = nullptr;
    std::optional<int> threads;  ///< trace threads (0: all); empty: the timer's settings
};
/// scene/structure/batch, and "/sorted" for a batch traced in sorted order.
std::string benchmark_name(const std::string& scene, const AccelSpec& spec, BatchKind kind,
                           RayOrder order = RayOrder::recorded);

/// Runs traces through Google Benchmark with our own reporter, which collects the rate of
/// every repetition. With a JSON path, every run is also teed into Google Benchmark's
/// JSONReporter, which writes one document for the timer's whole life.
class TraceTimer {
public:
    explicit TraceTimer(const TimingSettings& settings, const std::string& json_path = {});
    ~TraceTimer();
    TraceTimer(const TraceTimer&) = delete;
    TraceTimer& operator=(const TraceTimer&) = delete;

    /// Registers one benchmark per trace (an untimed warm-up trace, then the timed loop),
    /// runs them and returns their throughput in order: empty for a batch without
    /// traceable rays. Leaves no benchmark registered.
    std::vector<std::optional<Throughput>> time(const std::vector<TimedTrace>& traces);

private:
    struct State;
    std::unique_ptr<State> state_;
};

/// The counting pass: one untimed trace of the batch with counters.
TraceCounters count_trace(const Accel& accel, const LoadedBatch& batch, int threads);

/// The row fields every command fills alike for a structure and a batch (no measurement).
ResultRow batch_row(const Scene& scene, const BuiltAccel& built, const LoadedBatch& batch, int threads,
                    const RunContext& context);
/// Counters per traceable ray, only those the structure fills; the others stay empty.
void set_counters(ResultRow& row, const CounterSupport& support, const TraceCounters& counters, std::size_t traced);
void set_throughput(ResultRow& row, const std::optional<Throughput>& throughput);

/// Times `built` on every batch (one Google Benchmark each), counts in a separate pass and
/// measures the peak RSS: one row per batch, without verification (mismatches, ties empty).
std::vector<ResultRow> bench_structure(const Scene& scene, const BuiltAccel& built,
                                       const std::vector<const LoadedBatch*>& batches, TraceTimer& timer,
                                       int threads, const RunContext& context);

/// The readable table of 'lsbench bench': one line per row.
void print_bench_table(std::FILE* out, const std::vector<ResultRow>& rows);

}  // namespace lsb
