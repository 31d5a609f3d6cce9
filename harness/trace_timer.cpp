#include "harness/trace_timer.h"

#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <stdexcept>

#include "core/error.h"
#include "harness/paired_ratio.h"
#include "harness/trace.h"

namespace lsb {
namespace {


constexpr const char* kRateCounter = "rays";

/// Appends the rate counter of every repetition run to `rates` (by the benchmark's position
/// among the traces, keyed by its name), and tees every report into Google Benchmark's
/// JSONReporter when there is one.
class CollectingReporter final : public benchmark::BenchmarkReporter {
public:
    CollectingReporter(const std::map<std::string, std::size_t>& index, std::vector<std::vector<double>>& rates,
                       benchmark::BenchmarkReporter* json, bool& json_started, const std::vector<TimedTrace>& traces)
        : index_(index), rates_(rates), json_(json), json_started_(json_started), traces_(traces) {}

    bool ReportContext(const Context& context) override {
        if (json_ && !json_started_) json_started_ = json_->ReportContext(context);
        return true;
    }

    void ReportRuns(const std::vector<Run>& runs) override {
        if (json_) json_->ReportRuns(as_json_entries(runs));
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

private:
    /// The runs as the JSON lists them: an interleaved round ("NAME/round:K") is repetition K-1
    /// of an entry named NAME alone, so that compare.py pairs a row's rounds across two files;
    /// each with its trace's user counters.
    std::vector<Run> as_json_entries(std::vector<Run> runs) const {
        for (Run& run : runs) {
            const auto it = index_.find(run.run_name.function_name);
            if (it == index_.end()) continue;
            for (const auto& [name, value] : traces_[it->second].user_counters) run.counters[name] = benchmark::Counter(value);
            const std::string& name = run.run_name.function_name;
            if (const auto round = name.rfind("/round:"); round != std::string::npos) {
                run.repetition_index = std::stoll(name.substr(round + 7)) - 1;
                benchmark::BenchmarkName bare;  // without Google's "/min_time:.../real_time" too
                bare.function_name = name.substr(0, round);
                run.run_name = bare;
            }
        }
        return runs;
    }

    const std::map<std::string, std::size_t>& index_;
    std::vector<std::vector<double>>& rates_;
    benchmark::BenchmarkReporter* json_;
    bool& json_started_;
    const std::vector<TimedTrace>& traces_;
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
    for (double r : rates) t.rounds.push_back(r / 1e6);
    return t;
}

/// Per frame (TimedTrace::frame; -1 a frame of its own), the traces it sums.
std::vector<std::vector<std::size_t>> frames_of(const std::vector<TimedTrace>& traces) {
    std::map<int, std::size_t> slot;
    std::vector<std::vector<std::size_t>> frames;
    for (std::size_t i = 0; i < traces.size(); ++i) {
        if (traces[i].batch->traceable.rays.empty()) continue;  // untimed: weighs nothing
        if (traces[i].frame < 0) {
            frames.push_back({i});
            continue;
        }
        const auto [it, fresh] = slot.emplace(traces[i].frame, frames.size());
        if (fresh) frames.emplace_back();
        frames[it->second].push_back(i);
    }
    return frames;
}

/// A frame's seconds per round (sum of traceable rays / rate), over the rounds all its traces ran.
std::vector<double> frame_seconds(const std::vector<TimedTrace>& traces, const std::vector<std::size_t>& frame,
                                  const std::vector<std::vector<double>>& rates) {
    std::size_t rounds = SIZE_MAX;
    for (std::size_t i : frame) rounds = std::min(rounds, rates[i].size());
    std::vector<double> seconds(rounds == SIZE_MAX ? 0 : rounds, 0.0);
    for (std::size_t i : frame)
        for (std::size_t k = 0; k < seconds.size(); ++k)
            seconds[k] += double(traces[i].batch->traceable.rays.size()) / rates[i][k];
    return seconds;
}

/// Per frame, the widest relative half-width of its paired 95 % intervals against every other
/// frame of its compare key (keys[f]; an empty key pairs with all); empty where one of them has
/// no interval yet (too few rounds) or there is nothing to pair.
std::vector<std::optional<double>> widest_half_widths(const std::vector<std::vector<double>>& seconds,
                                                      const std::vector<std::string>& keys) {
    std::vector<std::optional<double>> widest(seconds.size());
    for (std::size_t f = 0; f < seconds.size(); ++f) {
        bool open = false, paired = false;
        double w = 0;
        for (std::size_t g = 0; g < seconds.size() && !open; ++g) {
            if (g == f || (!keys[f].empty() && !keys[g].empty() && keys[f] != keys[g])) continue;
            paired = true;
            const std::optional<double> h = seconds[f].empty() || seconds[g].empty()
                                                ? std::nullopt
                                                : paired_ratio(seconds[f], seconds[g]).half_width();
            if (h) w = std::max(w, *h);
            else open = true;
        }
        if (paired && !open) widest[f] = w;
    }
    return widest;
}

/// Whether a frame still needs rounds: it has a partner of its key and no interval within ±w.
bool undecided(const std::optional<double>& half_width, bool has_partner, double w) {
    return has_partner && (!half_width || *half_width > w);
}

}  // namespace

void check_timing_settings(const TimingSettings& s) {
    if (s.repetitions < 1 || s.repetitions > 1000)
        throw InputError(fmt::format("--repetitions {} is out of range (1..1000)", s.repetitions));
    if (!(s.min_time_s > 0) || !std::isfinite(s.min_time_s))
        throw InputError(fmt::format("--min-time {} must be a positive number of seconds", s.min_time_s));
    if (s.threads < 0) throw InputError(fmt::format("--threads {} must be >= 0 (0: all)", s.threads));
    if (!(s.until_ci >= 0 && s.until_ci < 1))
        throw InputError(fmt::format("--until-ci {} must be a relative half-width in [0, 1), e.g. 0.03", s.until_ci));
    if (s.until_ci > 0 && (s.max_repetitions < s.repetitions || s.max_repetitions > 1000))
        throw InputError(fmt::format("--max-repetitions {} must be in --repetitions {}..1000", s.max_repetitions,
                                     s.repetitions));
}

std::string benchmark_name(const std::string& scene, const AccelSpec& spec, BatchKind kind, RayOrder order) {
    std::string name = scene + "/" + spec.canonical() + "/" + batch_name(kind);
    if (order != RayOrder::recorded) name.append("/").append(ray_order_name(order));
    return name;
}

namespace {

/// A cold trace's benchmark: a repetition is one trace of the batch, whatever the minimum time;
/// Google Benchmark keeps the seconds spent inside the chunks (manual time), not the flushes.
void register_cold(const std::string& name, const TimedTrace& t, std::shared_ptr<CacheEvictor> evictor,
                   const TimingSettings& s) {
    benchmark::RegisterBenchmark(name.c_str(), [t, evictor](benchmark::State& state) {
        const std::vector<Ray>& rays = t.batch->traceable.rays;
        for (auto _ : state) state.SetIterationTime(trace_cold(*t.accel, rays, t.batch->batch.kind, *evictor));
        state.counters[kRateCounter] =
            benchmark::Counter(double(rays.size()) * double(state.iterations()), benchmark::Counter::kIsRate);
    })
        ->Repetitions(s.interleave ? 1 : s.repetitions)
        ->Iterations(1)  // one trace of the batch: 256 rays cost 5-10 ms of flushing per chunk
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond);
}

}  // namespace

struct TraceTimer::State {
    TimingSettings settings;
    std::shared_ptr<CacheEvictor> evictor;  ///< made for the first cold trace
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

void TraceTimer::add_context(const std::string& key, const std::string& value) {
    if (state_->json) benchmark::AddCustomContext(key, value);
}

TraceTimer::~TraceTimer() {
    if (!state_->json) return;
    if (!state_->json_started) state_->json->ReportContext(benchmark::BenchmarkReporter::Context());
    state_->json->Finalize();
}

void TraceTimer::run_rounds(const std::vector<TimedTrace>& traces, int from, int to, Rates& rates) {
    const TimingSettings& s = state_->settings;
    // Interleaved: one benchmark per (round, trace), registered round by round (Google Benchmark
    // runs them in registration order); otherwise one per trace with all its repetitions.
    // Within a round the traces of one batch run next to each other (A1 B1 A2 B2 ...), so that a
    // neighbour's burst of a second or two hits both sides of a pair, not one structure's frame.
    std::vector<std::size_t> order(traces.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::map<const LoadedBatch*, std::size_t> first_of;
    for (std::size_t i = 0; i < traces.size(); ++i) first_of.emplace(traces[i].batch, i);
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return first_of[traces[a].batch] < first_of[traces[b].batch]; });
    std::map<std::string, std::size_t> index;
    for (int round = from; round < to; ++round) {
        for (const std::size_t i : order) {
            const TimedTrace& t = traces[i];
            if (t.batch->traceable.rays.empty()) continue;  // nothing to time
            const std::string name = s.interleave ? fmt::format("{}/round:{}", t.name, round + 1) : t.name;
            if (!index.emplace(name, i).second) throw std::logic_error("duplicate benchmark name " + t.name);
            const int threads = t.threads.value_or(s.threads);
            if (t.cache == CacheState::cold) {
                if (resolve_threads(threads) != 1)
                    throw InputError(fmt::format("{}: cold timing traces on one thread; it was asked for {} (--threads 1)",
                                                 t.name, resolve_threads(threads)));
                if (!state_->evictor) state_->evictor = std::make_shared<CacheEvictor>();
                register_cold(name, t, state_->evictor, s);
                continue;
            }
            benchmark::RegisterBenchmark(name.c_str(), [t, threads, warm = rates.warmed[i]](benchmark::State& state) {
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
    if (index.empty()) return;
    CollectingReporter reporter(index, rates.rates, state_->json.get(), state_->json_started, traces);
    benchmark::RunSpecifiedBenchmarks(&reporter);
    benchmark::ClearRegisteredBenchmarks();
}

std::vector<std::optional<Throughput>> TraceTimer::time(const std::vector<TimedTrace>& traces) {
    const TimingSettings& s = state_->settings;
    Rates rates{std::vector<std::vector<double>>(traces.size()), {}};
    for (std::size_t i = 0; i < traces.size(); ++i) rates.warmed.push_back(std::make_shared<bool>(false));
    const std::vector<std::vector<std::size_t>> frames = frames_of(traces);
    std::vector<std::string> keys;
    for (const auto& f : frames) keys.push_back(traces[f.front()].compare_key);
    std::vector<bool> partnered(frames.size(), false);
    for (std::size_t f = 0; f < frames.size(); ++f)
        for (std::size_t g = 0; g < frames.size(); ++g)
            partnered[f] = partnered[f] || (g != f && (keys[f].empty() || keys[g].empty() || keys[f] == keys[g]));
    const auto widths = [&] {
        std::vector<std::vector<double>> seconds;
        for (const auto& f : frames) seconds.push_back(frame_seconds(traces, f, rates.rates));
        return widest_half_widths(seconds, keys);
    };
    int rounds = s.interleave ? s.repetitions : 1;
    run_rounds(traces, 0, rounds, rates);
    const int cap = s.interleave && s.until_ci > 0 ? s.max_repetitions : rounds;
    for (std::vector<std::optional<double>> w = widths(); rounds < cap; w = widths()) {
        double worst = 0;
        bool open = false, formed = true;
        for (std::size_t f = 0; f < w.size(); ++f) {
            if (!undecided(w[f], partnered[f], s.until_ci)) continue;
            open = true;
            if (w[f]) worst = std::max(worst, *w[f]);
            else formed = false;
        }
        if (!open) break;  // every paired frame interval within ±until_ci
        fmt::print(stderr, "  round {} of at most {}: the widest paired interval is {}, above ±{:.1f} %\n", rounds + 1,
                   cap, formed ? fmt::format("±{:.1f} %", 100 * worst) : std::string("not formed yet (< 6 rounds)"),
                   100 * s.until_ci);
        run_rounds(traces, rounds, rounds + 1, rates);
        ++rounds;
    }
    std::vector<std::optional<Throughput>> out(traces.size());
    for (std::size_t i = 0; i < traces.size(); ++i) out[i] = throughput_of(rates.rates[i]);
    if (!s.interleave) return out;
    const std::vector<std::optional<double>> w = widths();
    for (std::size_t f = 0; f < frames.size(); ++f)
        for (std::size_t i : frames[f])
            if (out[i]) out[i]->ci_halfwidth = w[f];
    return out;
}

}  // namespace lsb
