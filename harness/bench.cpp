#include "harness/bench.h"

#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>

#include "core/error.h"
#include "harness/verify_batch.h"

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

std::optional<double> per_ray(bool supported, std::uint64_t value, std::size_t rays) {
    if (!supported || rays == 0) return std::nullopt;
    return double(value) / double(rays);
}

std::string cell(const std::optional<double>& v, const char* format_spec = "{:.2f}") {
    return v ? fmt::format(fmt::runtime(format_spec), *v) : std::string("-");
}

}  // namespace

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

std::vector<LoadedBatch> load_batches(const std::string& dir, const std::vector<BatchKind>& kinds,
                                      std::uint64_t scene_hash) {
    std::vector<LoadedBatch> out;
    for (BatchKind kind : kinds) {
        out.push_back(loaded_batch(read_batch(batch_path(dir, kind), scene_hash)));
    }
    return out;
}

LoadedBatch loaded_batch(RayBatch batch) {
    LoadedBatch b;
    b.traceable = select_traceable(batch.rays);
    b.coherence = batch_coherence(batch.rays);
    b.batch = std::move(batch);
    return b;
}

void check_timing_settings(const TimingSettings& s) {
    if (s.repetitions < 1 || s.repetitions > 1000)
        throw InputError(fmt::format("--repetitions {} is out of range (1..1000)", s.repetitions));
    if (!(s.min_time_s > 0) || !std::isfinite(s.min_time_s))
        throw InputError(fmt::format("--min-time {} must be a positive number of seconds", s.min_time_s));
    if (s.threads < 0) throw InputError(fmt::format("--threads {} must be >= 0 (0: all)", s.threads));
}

void put_in_order(LoadedBatch& batch, RayOrder order, const Aabb& bounds) {
    if (order == batch.order) return;
    if (order == RayOrder::sorted) {
        batch.traceable = sorted_by_octant_and_origin(batch.traceable, bounds);
    } else {
        batch.traceable = select_traceable(batch.batch.rays);
    }
    batch.order = order;
}

std::string benchmark_name(const std::string& scene, const AccelSpec& spec, BatchKind kind, RayOrder order) {
    return scene + "/" + spec.canonical() + "/" + batch_name(kind) + (order == RayOrder::sorted ? "/sorted" : "");
}

TraceCounters count_trace(const Accel& accel, const LoadedBatch& batch, int threads) {
    TraceCounters counters;
    const std::vector<Ray>& rays = batch.traceable.rays;
    const Coherence coherence = coherence_of(batch.batch.kind);
    if (is_any_hit(batch.batch.kind)) {
        std::vector<std::uint8_t> occluded(rays.size());
        trace_occluded_compact(accel, rays, threads, occluded, &counters, coherence);
    } else {
        std::vector<Hit> hits(rays.size());
        trace_closest_compact(accel, rays, threads, hits, &counters, coherence);
    }
    return counters;
}

ResultRow batch_row(const Scene& scene, const BuiltAccel& built, const LoadedBatch& batch, int threads,
                    const RunContext& context) {
    ResultRow row;
    row.scene = scene.name;
    row.prims = scene.prim_count();
    row.structure = built.spec.name;
    row.params = params_of(built.spec);
    row.batch = batch_name(batch.batch.kind);
    row.rays = batch.batch.rays.size();
    row.threads = resolve_threads(threads);
    row.build_s = built.build_s;
    row.memory_bytes = double(built.accel->memory().total());
    row.context = context;
    row.view = int(batch.batch.view);
    row.untraceable = batch.traceable.untraceable();
    row.coherence = batch.coherence;
    row.accel_settings = built.accel->settings();
    row.order = ray_order_name(batch.order);
    for (const auto& [what, count] : built.accel->shape())
        row.shape += fmt::format("{}{}={}", row.shape.empty() ? "" : ";", what, count);
    return row;
}

void set_counters(ResultRow& row, const CounterSupport& support, const TraceCounters& counters, std::size_t traced) {
    row.node_visits_per_ray = per_ray(support.node_visits, counters.node_visits, traced);
    row.prim_tests_per_ray = per_ray(support.prim_tests, counters.prim_tests, traced);
    row.ls_lookups_per_ray = per_ray(support.linespace, counters.ls_lookups, traced);
    row.ls_skips_per_ray = per_ray(support.linespace, counters.ls_skips, traced);
}

void set_throughput(ResultRow& row, const std::optional<Throughput>& t) {
    if (!t) return;
    row.mrays_per_s = t->mrays_per_s;
    row.mrays_per_s_stddev = t->stddev;
    row.repetitions = t->repetitions;
    row.mrays_per_s_median = t->median;
    row.mrays_per_s_min = t->min;
    row.mrays_per_s_max = t->max;
}

std::vector<ResultRow> bench_structure(const Scene& scene, const BuiltAccel& built,
                                       const std::vector<const LoadedBatch*>& batches, TraceTimer& timer,
                                       int threads, const RunContext& context) {
    for (const LoadedBatch* b : batches) check_answerable(*built.accel, built.spec.canonical(), b->batch.kind);
    std::vector<TimedTrace> traces;
    for (const LoadedBatch* b : batches)
        traces.push_back(
            {benchmark_name(scene.name, built.spec, b->batch.kind, b->order), built.accel.get(), b, threads});
    const std::vector<std::optional<Throughput>> times = timer.time(traces);
    const CounterSupport support = built.accel->counter_support();
    std::vector<ResultRow> rows;
    for (std::size_t i = 0; i < batches.size(); ++i) {
        ResultRow row = batch_row(scene, built, *batches[i], threads, context);
        set_throughput(row, times[i]);
        set_counters(row, support, count_trace(*built.accel, *batches[i], threads), batches[i]->traceable.rays.size());
        row.peak_rss_bytes = double(peak_rss_bytes());
        row.mismatches.reset();  // bench does not verify; 'lsbench verify' and 'sweep' do
        row.ties.reset();
        rows.push_back(std::move(row));
    }
    return rows;
}

void print_bench_table(std::FILE* out, const std::vector<ResultRow>& rows) {
    fmt::print(out, "{:<28} {:<9} {:>9} {:>20} {:>8} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9}\n", "structure", "batch",
               "rays", "Mrays/s", "build s", "MiB", "nodes/ray", "prims/ray", "ls look", "ls skip", "peak MiB");
    for (const ResultRow& r : rows) {
        const std::string spec = r.params.empty() ? r.structure : r.structure + ":" + r.params;
        std::string rate = cell(r.mrays_per_s, "{:.3f}");
        if (r.mrays_per_s_stddev) rate += fmt::format(" ± {:.3f}", *r.mrays_per_s_stddev);
        const auto mib = [](const std::optional<double>& b) {
            return b ? std::optional<double>(*b / double(1u << 20)) : std::nullopt;
        };
        fmt::print(out, "{:<28} {:<9} {:>9} {:>20} {:>8} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9}\n", spec, r.batch, r.rays,
                   rate, cell(r.build_s, "{:.3f}"), cell(mib(r.memory_bytes), "{:.1f}"), cell(r.node_visits_per_ray),
                   cell(r.prim_tests_per_ray), cell(r.ls_lookups_per_ray), cell(r.ls_skips_per_ray),
                   cell(mib(r.peak_rss_bytes), "{:.0f}"));
    }
    std::fflush(out);
}

}  // namespace lsb
