#pragma once
/// The timed pass of 'lsbench bench', 'sweep' and 'update': Google Benchmark times the shared
/// trace loop over a loaded batch with counters off, repetition by repetition.
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/accel.h"
#include "harness/batch_set.h"
#include "harness/cache_state.h"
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
    /// Interleaved only: after `repetitions` rounds, keep adding rounds, up to max_repetitions,
    /// until the 95 % interval of every paired frame ratio (TimedTrace::frame, between frames of
    /// one compare key) is within ±until_ci of its median (0: a fixed number of rounds).
    double until_ci = 0;
    int max_repetitions = 0;  ///< the cap of until_ci (>= repetitions)
};
/// Throws InputError for repetitions < 1, min_time_s <= 0, threads < 0, until_ci outside
/// [0, 1) or a cap below the repetitions.
void check_timing_settings(const TimingSettings& settings);

/// The rate over the timed repetitions: mean and sample standard deviation.
struct Throughput {
    double mrays_per_s = 0;
    std::optional<double> stddev;  ///< empty with a single repetition
    double median = 0, min = 0, max = 0;
    int repetitions = 0;
    std::vector<double> rounds;  ///< Mrays/s of each repetition, in the order they ran
    /// Interleaved: the widest relative half-width of the 95 % intervals of this trace's frame
    /// against the other frames of its time() call with its compare key when timing stopped;
    /// empty below 6 rounds or without such a frame.
    std::optional<double> ci_halfwidth;
};

/// One Google Benchmark: a structure tracing the traceable rays of one batch.
struct TimedTrace {
    std::string name;  ///< scene/structure/batch[/sorted], e.g. "bunny/linespace:N=9,d=3/bounce1"
    const Accel* accel = nullptr;
    const LoadedBatch* batch = nullptr;
    std::optional<int> threads;  ///< trace threads (0: all); empty: the timer's settings
    /// Traces of the same frame (a plan row's batches) sum, per round, into one frame time
    /// (traceable rays / rate); interleaved timing pairs the frames of a call round by round.
    /// -1: the trace is a frame of its own.
    int frame = -1;
    /// until_ci and ci_halfwidth pair a frame only with the frames of the same compare key
    /// (e.g. the parameters, to pair a line space with its N-tree); empty keys pair with all.
    std::string compare_key;
    /// Cold: chunk by chunk on one thread, the caches flushed before each chunk, only the chunks
    /// timed (cache_state.h); `threads` must resolve to 1.
    CacheState cache = CacheState::warm;
    /// Added to its entries in the JSON (the row's counters, result_user_counters); not timed.
    std::map<std::string, double> user_counters{};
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
    /// traceable rays. Interleaved, the rounds run A B C A B C ..., with until_ci until the
    /// frames' paired intervals decide. Leaves no benchmark registered.
    std::vector<std::optional<Throughput>> time(const std::vector<TimedTrace>& traces);
    /// With a JSON path: `key: value` in the JSON's context (before the first time()).
    void add_context(const std::string& key, const std::string& value);

private:
    /// Every trace's rates so far and whether it had its warm-up trace.
    struct Rates {
        std::vector<std::vector<double>> rates;
        std::vector<std::shared_ptr<bool>> warmed;
    };
    /// Runs rounds [from, to) of the traces (not interleaved: every repetition of each trace).
    void run_rounds(const std::vector<TimedTrace>& traces, int from, int to, Rates& rates);
    struct State;
    std::unique_ptr<State> state_;
};

}  // namespace lsb
