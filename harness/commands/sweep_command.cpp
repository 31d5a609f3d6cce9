// lsbench sweep: a plan of scene x structure x batches, recorded once, verified against
// Embree, timed, and appended row by row to DIR/results.csv (resumable).
#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <iterator>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>

#include "core/error.h"
#include "harness/batch_set.h"
#include "harness/commands/commands.h"
#include "harness/result_columns.h"
#include "harness/result_rows.h"
#include "harness/results_csv.h"
#include "harness/sweep_plan.h"
#include "harness/trace_timer.h"
#include "harness/verify_batch.h"
#include "io/scene_loader.h"

namespace lsb {
namespace {

/// What identifies a row of results.csv for --resume: scene, structure, params, batch, view,
/// the number of threads it ran with, its cache state and its ray order.
using RowKey = std::string;
RowKey row_key(const std::string& scene, const std::string& structure, const std::string& params,
               const std::string& batch, int view, int threads, const std::string& cache, const std::string& order) {
    return fmt::format("{}\x1f{}\x1f{}\x1f{}\x1f{}\x1f{}\x1f{}\x1f{}", scene, structure, params, batch, view,
                       threads, cache, order);
}

/// Rows already in results.csv, with their status. A last line cut short by a kill is
/// dropped from the file, so that it is measured again.
std::map<RowKey, std::string> read_finished_rows(const std::string& path) {
    std::map<RowKey, std::string> done;
    std::ifstream in(path, std::ios::binary);
    if (!in) return done;
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    in.close();
    if (!text.empty() && text.back() != '\n') {
        text.erase(text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1);
        std::filesystem::resize_file(path, text.size());
        fmt::print(stderr, "sweep: dropped a partly written last line of {}\n", path);
    }
    std::size_t pos = 0;
    bool header = true;
    std::map<std::string, std::size_t> col;
    while (pos < text.size()) {
        const std::size_t end = text.find('\n', pos);
        const std::string line = text.substr(pos, end - pos);
        pos = end + 1;
        const std::vector<std::string> f = split_csv_line(line);
        if (header) {
            if (line != csv_header())
                throw InputError(fmt::format("{} has other columns than this lsbench writes; resume into a new --out",
                                             path));
            for (std::size_t i = 0; i < f.size(); ++i) col[f[i]] = i;
            header = false;
            continue;
        }
        if (f.size() != col.size()) throw InputError(fmt::format("{}: malformed row '{}'", path, line));
        done[row_key(f[col["scene"]], f[col["structure"]], f[col["params"]], f[col["batch"]],
                     std::stoi(f[col["view"]]), std::stoi(f[col["threads"]]), f[col["cache"]], f[col["order"]])] =
            f[col["status"]];
    }
    return done;
}

/// The scene of the current plan rows, its Embree reference (built on first use) and the
/// batches of the current ray folder with Embree's answers (traced on first use).
struct SweepState {
    std::string scene_arg;
    std::unique_ptr<Scene> scene;
    std::string scene_error;  ///< why the scene did not load
    std::unique_ptr<BuiltAccel> reference;
    std::string rays_dir;
    std::map<BatchKind, LoadedBatch> batches;  ///< as recorded
    std::map<std::pair<BatchKind, RayOrder>, LoadedBatch> ordered;  ///< in another order, made on first use
    std::map<BatchKind, ReferenceAnswers> answers;  ///< in batch order, whatever order they were traced in
};

std::string read_text(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// The rows of shard "K/N": plan rows K, K + N, K + 2N, ... (1-based).
std::vector<PlanRow> shard_of(const std::vector<PlanRow>& plan, const std::string& text) {
    unsigned k = 0, n = 0;
    char slash = 0, extra = 0;
    if (std::sscanf(text.c_str(), "%u%c%u%c", &k, &slash, &n, &extra) != 3 || slash != '/' || n < 1 || k < 1 || k > n)
        throw InputError(fmt::format("--shard '{}' is not K/N with 1 <= K <= N (e.g. 1/4)", text));
    std::vector<PlanRow> out;
    for (std::size_t i = k - 1; i < plan.size(); i += n) out.push_back(plan[i]);
    return out;
}

/// DIR/sweep.txt: which plan (and its FNV-1a hash), shard and commit made DIR/results.csv, for
/// scripts/lsb merge to refuse joining shards of different plans or commits.
void write_sweep_note(const SweepOptions& o, const std::string& plan_text) {
    std::ofstream note(o.out + "/sweep.txt", std::ios::trunc);
    note << "plan=" << o.plan << "\n"
         << "plan_hash=" << fmt::format("{:016x}", fnv1a64(plan_text.data(), plan_text.size())) << "\n"
         << "shard=" << (o.shard.empty() ? "1/1" : o.shard) << "\n"
         << "git_sha=" << RunContext::current().git_sha << "\n";
    if (!note) throw InputError(fmt::format("cannot write '{}/sweep.txt'", o.out));
}

TimingSettings timing_settings(const SweepOptions& o) {
    TimingSettings s{o.threads, o.repetitions, o.min_time_s, true};
    s.until_ci = o.until_ci;
    s.max_repetitions = o.max_repetitions;
    return s;
}

class Sweep {
public:
    Sweep(const SweepOptions& o, std::map<RowKey, std::string> finished)
        : o_(o), finished_(std::move(finished)), timer_(timing_settings(o), o.json),
          csv_(o.out + "/results.csv"), context_(RunContext::current()), default_order_(parse_ray_order(o.order)) {
        timer_.add_context("lsbench_git_sha", context_.git_sha);
    }

    /// Runs a group of plan rows on one scene and ray folder: builds each, verifies each of its
    /// pending batches against Embree, then times every verified (row, batch) in rounds, so that
    /// the rows compared with each other alternate (A B A B ...). Returns how many rows ran
    /// (0: every batch was already in results.csv).
    int run_group(const std::vector<const PlanRow*>& rows) {
        std::vector<Pending> group;
        std::uint64_t held = 0;
        int ran = 0;
        for (std::size_t i = 0; i < rows.size(); ++i) {
            const PlanRow* row = rows[i];
            Pending p{row, nullptr, {}, {}};
            const auto t0 = std::chrono::steady_clock::now();
            if (!prepare(*row, p.built, p.results, p.timed)) continue;
            ++ran;
            // A group verifies every row before its first round: say how far it got (minutes a row at 512²).
            fmt::print(stderr, "  row {}/{} of the group: {} built and verified, {} batches to time, {:.1f} s\n", i + 1,
                       rows.size(), row->accel.canonical(), p.timed.size(),
                       std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
            if (!p.built) continue;  // failed: its rows are written
            held += p.built->accel->memory().total();
            group.push_back(std::move(p));
            // Structures of a group stay built until they are timed; bound what they hold.
            if (held > default_memory_budget() / 2) {
                time_and_write(group);
                group.clear();
                held = 0;
            }
        }
        time_and_write(group);
        return ran;
    }

    bool any_mismatch() const { return mismatch_; }
    int failed() const { return failed_; }
    int written() const { return written_; }

private:
    /// A built row of a group, its verified batches awaiting their throughput.
    struct Pending {
        const PlanRow* row;
        std::unique_ptr<BuiltAccel> built;
        std::vector<ResultRow> results;
        std::vector<const LoadedBatch*> timed;  ///< their batches
    };

    /// Builds a row and verifies its pending batches: mismatched ones are written at once,
    /// verified ones go to `results` (and `timed`). False when nothing of the row is pending;
    /// `built` stays empty when the row failed (its failed rows are written).
    bool prepare(const PlanRow& row, std::unique_ptr<BuiltAccel>& built, std::vector<ResultRow>& results,
                 std::vector<const LoadedBatch*>& timed) {
        use_scene(row.scene);
        const std::string scene_name = state_.scene ? state_.scene->name : row.scene;
        std::vector<BatchKind> pending;
        for (BatchKind kind : row.batches) {
            const auto it = finished_.find(key(scene_name, row, kind));
            if (it == finished_.end()) pending.push_back(kind);
            else mismatch_ |= it->second == "mismatch";
        }
        if (pending.empty()) return false;
        if (!state_.scene) return fail(row, pending, state_.scene_error), true;
        try {
            use_rays(row);
        } catch (const std::exception& e) {
            return fail(row, pending, e.what()), true;
        }
        const std::uint64_t budget = row.memory_budget_bytes ? row.memory_budget_bytes : o_.memory_budget_bytes;
        try {
            built = std::make_unique<BuiltAccel>(build_structure(row.accel, *state_.scene, {threads(row), budget}));
        } catch (const std::exception& e) {  // refused (budget), out of memory: a failed row
            return fail(row, pending, e.what()), true;
        }
        const double peak = double(peak_rss_bytes());  // since its build (the group's earlier members resident)
        for (BatchKind kind : pending) {
            try {
                ResultRow r = verify(row, *built, kind);
                r.peak_rss_bytes = peak;
                if (r.status == "mismatch") {
                    write(r);
                } else {
                    results.push_back(std::move(r));
                    timed.push_back(&batch_in(kind, order(row)));
                }
            } catch (const std::exception& e) {
                fail(row, {kind}, e.what());
            }
        }
        return true;
    }

    /// Times the group's verified batches in rounds and writes their rows in plan order.
    void time_and_write(std::vector<Pending>& group) {
        std::vector<TimedTrace> traces;
        for (std::size_t f = 0; f < group.size(); ++f)  // a plan row's batches are one frame
            for (std::size_t j = 0; j < group[f].timed.size(); ++j) {
                const LoadedBatch* b = group[f].timed[j];
                const PlanRow& row = *group[f].row;
                const bool cold = row.cache == CacheState::cold;
                // Cold frames pair with cold ones only (ci_pairs all: every frame of a state).
                const std::string key = (cold ? "cold|" : "warm|") +
                                        (o_.ci_pairs == "all" ? std::string() : "params:" + params_of(row.accel));
                traces.push_back({benchmark_name(state_.scene->name, group[f].built->spec, b->batch.kind, b->order) +
                                      fmt::format("/threads:{}", resolve_threads(threads(row))) + (cold ? "/cold" : ""),
                                  group[f].built->accel.get(), b, threads(row), int(f), key, row.cache,
                                  result_user_counters(group[f].results[j])});
            }
        if (traces.empty()) return;
        // Unique over resumed runs too: the run's start and its count of timed groups.
        const std::string timing_group = fmt::format("{}#{}", context_.date, ++timed_groups_);
        const std::vector<std::optional<Throughput>> times = timer_.time(traces);
        const RunContext timed = context_.now();  // the rows' date: when their rounds ended
        std::size_t k = 0;
        for (Pending& p : group)
            for (ResultRow& r : p.results) {
                set_throughput(r, times[k++]);
                r.context = timed;
                r.timing_group = timing_group;
                write(r);
                fmt::print("sweep {} {}:{} {} ({} thread{}{}): {} rays, {}, {}\n", r.scene, r.structure, r.params,
                           r.batch, r.threads, r.threads == 1 ? "" : "s", r.cache == "cold" ? ", cold" : "", r.rays,
                           r.false_occlusions ? fmt::format("{} false occlusions", *r.false_occlusions)
                                              : fmt::format("{} mismatches, {} ties", *r.mismatches, *r.ties),
                           r.mrays_per_s ? fmt::format("{:.3f} Mrays/s", *r.mrays_per_s) : "not timed");
            }
        std::fflush(stdout);
    }

    RowKey key(const std::string& scene, const PlanRow& row, BatchKind kind) const {
        return row_key(scene, row.accel.name, params_of(row.accel), batch_name(kind), row.view,
                       resolve_threads(threads(row)), cache_state_name(row.cache), ray_order_name(order(row)));
    }

    /// The row's own ray order, else the sweep's --order.
    RayOrder order(const PlanRow& row) const { return row.order ? *row.order : default_order_; }

    /// The current folder's batch of `kind` in `order`: the recorded one, or a copy put in order
    /// once and kept while the folder is in use (the same for every structure).
    const LoadedBatch& batch_in(BatchKind kind, RayOrder order) {
        if (order == RayOrder::recorded) return state_.batches.at(kind);
        const auto key = std::make_pair(kind, order);
        auto it = state_.ordered.find(key);
        if (it == state_.ordered.end()) {
            LoadedBatch copy = state_.batches.at(kind);
            put_in_order(copy, order, state_.scene->bounds);
            it = state_.ordered.emplace(key, std::move(copy)).first;
        }
        return it->second;
    }

    /// The row's own thread count, else the sweep's. The reference (Embree) and the
    /// recording always use the sweep's: they are shared by every row.
    int threads(const PlanRow& row) const { return row.threads ? row.threads : o_.threads; }

    void use_scene(const std::string& arg) {
        if (arg == state_.scene_arg) return;
        state_.reference.reset();  // before the scene it was built over
        state_ = SweepState{};
        state_.scene_arg = arg;
        try {
            state_.scene = std::make_unique<Scene>(load_scene(arg));
        } catch (const std::exception& e) {
            state_.scene_error = e.what();
        }
    }

    const BuiltAccel& reference() {
        if (!state_.reference)
            state_.reference =
                std::make_unique<BuiltAccel>(build_structure(parse_accel_spec("embree"), *state_.scene, {o_.threads, 0}));
        return *state_.reference;
    }

    /// Reads the row's ray folder; records it first unless every batch is there, of this
    /// scene, view and resolution, with their pixel files (any row may ask for the tiled order).
    void use_rays(const PlanRow& row) {
        const std::string dir = o_.out + "/rays/" + ray_folder_name(row);
        if (dir == state_.rays_dir) return;
        state_.rays_dir.clear();
        state_.batches.clear();
        state_.ordered.clear();
        state_.answers.clear();
        const RecordConfig config = plan_record_config(row);
        const std::vector<BatchKind> kinds = recorded_kinds(config);
        std::vector<LoadedBatch> loaded;
        try {
            loaded = load_batches(dir, kinds, state_.scene->hash);
            for (const LoadedBatch& b : loaded)
                if (b.batch.view != std::uint32_t(row.view) || b.batch.resolution != std::uint32_t(row.resolution))
                    throw InputError("recorded with another view or resolution");
                else if (b.batch.pixels.empty())  // by an older lsbench: record the same rays, with pixels
                    throw InputError("recorded without pixel files");
        } catch (const InputError&) {
            loaded.clear();
            for (RayBatch& b : record_into(*state_.scene, *reference().accel, config, dir, o_.threads)) {
                loaded.push_back(loaded_batch(std::move(b)));
            }
        }
        for (LoadedBatch& b : loaded) state_.batches[b.batch.kind] = std::move(b);
        state_.rays_dir = dir;
    }

    /// Verifies one batch against Embree: its row, with counters, mismatches and ties, status
    /// "mismatch" when it has any (a wrong answer is not timed).
    ResultRow verify(const PlanRow& row, const BuiltAccel& built, BatchKind kind) {
        const Scene& scene = *state_.scene;
        const LoadedBatch& batch = batch_in(kind, order(row));
        auto answers = state_.answers.find(kind);
        if (answers == state_.answers.end())
            answers = state_.answers
                          .emplace(kind, trace_reference(*reference().accel, batch.batch, batch.traceable, o_.threads))
                          .first;
        TraceCounters counters;
        const Tally tally =
            verify_batch(scene, ExactnessRule::for_scene(scene, o_.relative_tolerance), batch.batch, batch.traceable,
                         *built.accel, *reference().accel, answers->second, threads(row), counters,
                         built.spec.canonical(), row.cache);
        ResultRow out = batch_row(scene, built, batch, threads(row), context_.now());  // redated when timed
        out.cache = cache_state_name(row.cache);
        set_counters(out, built.accel->counter_support(), counters, batch.traceable.rays.size());
        set_tally(out, tally);
        if (tally.mismatches) {
            mismatch_ = true;
            fmt::print("sweep {} {} {}: {} mismatches, not timed\n", scene.name, built.spec.canonical(),
                       batch_name(kind), tally.mismatches);
        }
        return out;
    }

    /// One "failed" row per pending batch: the structure (or scene, or recording) refused.
    void fail(const PlanRow& row, const std::vector<BatchKind>& pending, const std::string& why) {
        fmt::print(stderr, "sweep: plan line {}: {} on {} failed: {}\n", row.line, row.accel.canonical(), row.scene, why);
        for (BatchKind kind : pending) {
            ResultRow out;
            out.scene = state_.scene ? state_.scene->name : row.scene;
            out.prims = state_.scene ? state_.scene->prim_count() : 0;
            out.structure = row.accel.name;
            out.params = params_of(row.accel);
            out.batch = batch_name(kind);
            const auto b = state_.batches.find(kind);
            if (!state_.rays_dir.empty() && b != state_.batches.end()) {
                out.rays = b->second.batch.rays.size();
                out.untraceable = b->second.traceable.untraceable();
            }
            out.threads = resolve_threads(threads(row));
            out.context = context_.now();
            out.view = row.view;
            out.status = "failed";
            out.cache = cache_state_name(row.cache);
            out.order = ray_order_name(order(row));
            write(out);
            ++failed_;
        }
    }

    void write(const ResultRow& r) {
        csv_.write(r);
        finished_[row_key(r.scene, r.structure, r.params, r.batch, r.view, r.threads, r.cache, r.order)] = r.status;
        ++written_;
    }

    const SweepOptions& o_;
    std::map<RowKey, std::string> finished_;
    TraceTimer timer_;
    ResultsCsvWriter csv_;
    RunContext context_;
    RayOrder default_order_;  ///< --order, for rows whose plan gives none
    SweepState state_;
    bool mismatch_ = false;
    int failed_ = 0, written_ = 0, timed_groups_ = 0;
};

}  // namespace

int run_sweep(const SweepOptions& o) {
    check_timing_settings(timing_settings(o));
    parse_ray_order(o.order);  // a bad --order fails before any work
    if (o.ci_pairs != "params" && o.ci_pairs != "all")
        throw InputError(fmt::format("--ci-pairs '{}' is neither params nor all", o.ci_pairs));
    if (!(o.relative_tolerance >= 0) || !std::isfinite(o.relative_tolerance))
        throw InputError(fmt::format("--tolerance {} must be a number >= 0", o.relative_tolerance));
    std::vector<PlanRow> plan = read_plan(o.plan);
    const std::string plan_text = read_text(o.plan);
    if (!o.shard.empty()) plan = shard_of(plan, o.shard);
    for (const PlanRow& row : plan)
        if (row.cache == CacheState::cold && resolve_threads(row.threads ? row.threads : o.threads) != 1)
            throw InputError(fmt::format("{} line {}: cache cold times one thread; give the row threads 1 or run the "
                                         "sweep with --threads 1",
                                         o.plan, row.line));
    std::error_code ec;
    std::filesystem::create_directories(o.out + "/rays", ec);
    if (ec) throw InputError(fmt::format("cannot create output folder '{}': {}", o.out, ec.message()));
    const std::string results = o.out + "/results.csv";
    if (!o.resume && std::filesystem::exists(results) && std::filesystem::file_size(results) > 0)
        throw InputError(fmt::format("{} exists: rerun with --resume to continue it, or choose another --out", results));
    Sweep sweep(o, o.resume ? read_finished_rows(results) : std::map<RowKey, std::string>{});
    write_sweep_note(o, plan_text);

    // Rows on the same scene and ray folder form a group, timed together in rounds; groups run
    // in the order of their first row, rows in plan order within a group.
    std::vector<std::vector<const PlanRow*>> groups;
    std::map<std::string, std::size_t> group_of;
    for (const PlanRow& row : plan) {
        const std::string key = row.scene + "\x1f" + ray_folder_name(row);
        const auto [it, fresh] = group_of.emplace(key, groups.size());
        if (fresh) groups.emplace_back();
        groups[it->second].push_back(&row);
    }
    using clock = std::chrono::steady_clock;
    const auto start = clock::now();
    double run_seconds = 0;
    std::size_t done_rows = 0, run_rows = 0;
    for (std::size_t g = 0; g < groups.size(); ++g) {
        const auto& group = groups[g];
        const std::string scene = std::filesystem::path(group.front()->scene).filename().string();  // short for paths
        const auto t0 = clock::now();
        const int ran = sweep.run_group(group);
        done_rows += group.size();
        const double elapsed = std::chrono::duration<double>(clock::now() - start).count();
        if (ran == 0) {
            fmt::print(stderr, "[{}/{} rows] {}: {} rows already in {}, skipped\n", done_rows, plan.size(), scene,
                       group.size(), results);
            continue;
        }
        run_seconds += std::chrono::duration<double>(clock::now() - t0).count();
        run_rows += std::size_t(ran);
        const double remaining = run_seconds / double(run_rows) * double(plan.size() - done_rows);
        fmt::print(stderr, "[{}/{} rows] {}: {} rows built, verified and timed; elapsed {:.1f} s, ~{:.0f} s remaining\n",
                   done_rows, plan.size(), scene, ran, elapsed, remaining);
    }
    fmt::print(stderr, "sweep: {} rows written to {}, {} failed{}\n", sweep.written(), results, sweep.failed(),
               sweep.any_mismatch() ? ", MISMATCHES against Embree (exit 1)" : "");
    return sweep.any_mismatch() ? 1 : 0;
}

}  // namespace lsb
