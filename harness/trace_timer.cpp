#include "harness/trace_timer.h"

#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <stdexcept>

#include "core/error.h"
#include "harness/trace.h"

namespace lsb {
namespace {


constexpr const char* kRateCounter = "rays";

/// Collects the rate counter of every repetition run, keyed by benchmark name, and tees
/// every report into Google Benchmark's JSONReporter when there is one.
class CollectingReporter final : public benchmark::BenchmarkReporter {
public:
    /// `index`: benchmark name -> position among the `traces` (batches without traceable
    /// rays have no benchmark, so positions may run past index.size()).
    CollectingReporter(const std::map<std::string, std::size_t>& index, std::size_t traces,
                       benchmark::BenchmarkReporter* json, bool& json_started)
        : index_(index), rates_(traces), json_(json), json_started_(json_started) {}

    bool ReportContext(const Context& context) override {
        if (json_ && !json_started_) json_started_ = json_->ReportContext(context);
        return true;
    }

    void ReportRuns(const std::vector<Run>& runs) override {
        if (json_) json_->ReportRuns(runs);
        for (const Run& run : runs) {
            if (run.run_type != Run::RT_Iteration) continue;  // aggregates: we compute our own
            const auto it = index_.find(run.run_name.function_name);
            if (it == index_.end()) continue;
            const auto counter = run.counters.find(kRateCounter);
            if (run.error_occurred || counter == run.counters.end()) {
                fmt::print(stderr, "  {}: {}\n", it->first, run.error_occurred ? run.error_message : "no rate");
                continue;
            }
            rates_[it->second].push_back(counter->second.value);
            fmt::print(stderr, "  {} repetition {}/{}: {:.3f} Mrays/s\n", it->first, run.repetition_index + 1,
                       run.repetitions, counter->second.value / 1e6);
        }
    }
    // Finalize is not forwarded: the timer closes the JSON once, after its last run.

    const std::vector<double>& rates(std::size_t i) const { return rates_[i]; }

private:
    const std::map<std::string, std::size_t>& index_;
    std::vector<std::vector<double>> rates_;
    benchmark::BenchmarkReporter* json_;
    bool& json_started_;
};

std::optional<Throughput> throughput_of(const std::vector<double>& rates) {
    if (rates.empty()) return std::nullopt;
    double sum = 0;
    for (double r : rates) sum += r;
    Throughput t;
    t.repetitions = int(rates.size());
    const double mean = sum / double(rates.size());
    t.mrays_per_s = mean / 1e6;
    if (rates.size() > 1) {
        double sq = 0;
        for (double r : rates) sq += (r - mean) * (r - mean);
        t.stddev = std::sqrt(sq / double(rates.size() - 1)) / 1e6;  // sample stddev, as Google Benchmark's
    }
    std::vector<double> sorted = rates;
    std::sort(sorted.begin(), sorted.end());
    const std::size_t k = sorted.size();
    t.median = (k % 2 ? sorted[k / 2] : 0.5 * (sorted[k / 2 - 1] + sorted[k / 2])) / 1e6;
    t.min = sorted.front() / 1e6;
    t.max = sorted.back() / 1e6;
    return t;
}

}  // namespace

void check_timing_settings(const TimingSettings& s) {
    if (s.repetitions < 1 || s.repetitions > 1000)
        throw InputError(fmt::format("--repetitions {} is out of range (1..1000)", s.repetitions));
    if (!(s.min_time_s > 0) || !std::isfinite(s.min_time_s))
        throw InputError(fmt::format("--min-time {} must be a positive number of seconds", s.min_time_s));
    if (s.threads < 0) throw InputError(fmt::format("--threads {} must be >= 0 (0: all)", s.threads));
}

std::string benchmark_name(const std::string& scene, const AccelSpec& spec, BatchKind kind, RayOrder order) {
    return scene + "/" + spec.canonical() + "/" + batch_name(kind) + (order == RayOrder::sorted ? "/sorted" : "");
}

struct TraceTimer::State {
    TimingSettings settings;
    std::ofstream json_file;
    std::unique_ptr<benchmark::JSONReporter> json;
    bool json_started = false;
};

TraceTimer::TraceTimer(const TimingSettings& settings, const std::string& json_path)
    : state_(std::make_unique<State>()) {
    check_timing_settings(settings);
    state_->settings = settings;
    if (json_path.empty()) return;
    state_->json_file.open(json_path, std::ios::out | std::ios::trunc);
    if (!state_->json_file) throw InputError(fmt::format("cannot write JSON '{}'", json_path));
    state_->json = std::make_unique<benchmark::JSONReporter>();
    state_->json->SetOutputStream(&state_->json_file);
    state_->json->SetErrorStream(&std::cerr);
}

TraceTimer::~TraceTimer() {
    if (!state_->json) return;
    if (!state_->json_started) state_->json->ReportContext(benchmark::BenchmarkReporter::Context());
    state_->json->Finalize();
}

std::vector<std::optional<Throughput>> TraceTimer::time(const std::vector<TimedTrace>& traces) {
    const TimingSettings& s = state_->settings;
    // Interleaved: one benchmark per (repetition, trace), registered round by round (Google
    // Benchmark runs them in registration order); otherwise one per trace with its repetitions.
    const int rounds = s.interleave ? s.repetitions : 1;
    std::map<std::string, std::size_t> index;
    std::vector<std::shared_ptr<bool>> warmed(traces.size());
    for (auto& w : warmed) w = std::make_shared<bool>(false);
    for (int round = 0; round < rounds; ++round) {
        for (std::size_t i = 0; i < traces.size(); ++i) {
            const TimedTrace& t = traces[i];
            if (t.batch->traceable.rays.empty()) continue;  // nothing to time
            const std::string name = s.interleave ? fmt::format("{}/round:{}", t.name, round + 1) : t.name;
            if (!index.emplace(name, i).second) throw std::logic_error("duplicate benchmark name " + t.name);
            const int threads = t.threads.value_or(s.threads);
            benchmark::RegisterBenchmark(name.c_str(), [t, threads, warm = warmed[i]](benchmark::State& state) {
                const std::vector<Ray>& rays = t.batch->traceable.rays;
                const bool any_hit = is_any_hit(t.batch->batch.kind);
                const Coherence coherence = coherence_of(t.batch->batch.kind);
                std::vector<Hit> hits(any_hit ? 0 : rays.size());
                std::vector<std::uint8_t> occluded(any_hit ? rays.size() : 0);
                const auto trace = [&] {
                    if (any_hit) trace_occluded_compact(*t.accel, rays, threads, occluded, nullptr, coherence);
                    else trace_closest_compact(*t.accel, rays, threads, hits, nullptr, coherence);
                };
                if (!*warm) {  // one untimed warm-up trace per trace: caches, pages, arena
                    trace();
                    *warm = true;
                }
                for (auto _ : state) {
                    trace();
                    benchmark::ClobberMemory();
                }
                state.counters[kRateCounter] = benchmark::Counter(double(rays.size()) * double(state.iterations()),
                                                                  benchmark::Counter::kIsRate);
            })
                ->Repetitions(s.interleave ? 1 : s.repetitions)
                ->MinTime(s.min_time_s)
                ->UseRealTime()
                ->Unit(benchmark::kMillisecond);
        }
    }
    std::vector<std::optional<Throughput>> out(traces.size());
    if (index.empty()) return out;
    CollectingReporter reporter(index, traces.size(), state_->json.get(), state_->json_started);
    benchmark::RunSpecifiedBenchmarks(&reporter);
    benchmark::ClearRegisteredBenchmarks();
    for (const auto& [name, i] : index) out[i] = throughput_of(reporter.rates(i));
    return out;
}

}  // namespace lsb
