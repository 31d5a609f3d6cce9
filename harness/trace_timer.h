#pragma once
/// The timed pass of 'lsbench bench', 'sweep' and 'update': Google Benchmark times the shared
/// trace loop over a loaded batch with counters off, repetition by repetition.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/accel.h"
#include "harness/batch_set.h"
#include "harness/registry.h"

namespace lsb {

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

}  // namespace lsb
