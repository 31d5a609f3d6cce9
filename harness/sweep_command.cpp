// lsbench sweep: a plan of scene x structure x batches, recorded once, verified against
// Embree, timed, and appended row by row to DIR/results.csv (resumable).
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>

#include "harness/bench.h"
#include "harness/commands.h"
#include "core/error.h"
#include "io/scene_loader.h"
#include "harness/results_csv.h"
#include "harness/sweep_plan.h"
#include "harness/verify_batch.h"

namespace lsb {
namespace {

/// What identifies a row of results.csv for --resume: scene, structure, params, batch, view
/// and the number of threads it ran with.
using RowKey = std::string;
RowKey row_key(const std::string& scene, const std::string& structure, const std::string& params,
               const std::string& batch, int view, int threads) {
    return fmt::format("{}\x1f{}\x1f{}\x1f{}\x1f{}\x1f{}", scene, structure, params, batch, view, threads);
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
                     std::stoi(f[col["view"]]), std::stoi(f[col["threads"]]))] = f[col["status"]];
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
    std::map<BatchKind, LoadedBatch> batches;
    std::map<BatchKind, ReferenceAnswers> answers;
};

class Sweep {
public:
    Sweep(const SweepOptions& o, std::map<RowKey, std::string> finished)
        : o_(o), finished_(std::move(finished)), timer_({o.threads, o.repetitions, o.min_time_s}),
          csv_(o.out + "/results.csv"), context_(RunContext::current()) {}

    /// Runs one plan row; false when it was skipped (every batch already in results.csv).
    bool run(const PlanRow& row) {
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
        std::unique_ptr<BuiltAccel> built;
        try {
            built = std::make_unique<BuiltAccel>(build_structure(row.accel, *state_.scene, {threads(row), budget}));
        } catch (const std::exception& e) {  // refused (budget), out of memory: a failed row
            return fail(row, pending, e.what()), true;
        }
        for (BatchKind kind : pending) {
            try {
                measure(row, *built, kind);
            } catch (const std::exception& e) {
                fail(row, {kind}, e.what());
            }
        }
        return true;
    }

    bool any_mismatch() const { return mismatch_; }
    int failed() const { return failed_; }
    int written() const { return written_; }

private:
    RowKey key(const std::string& scene, const PlanRow& row, BatchKind kind) const {
        return row_key(scene, row.accel.name, params_of(row.accel), batch_name(kind), row.view,
                       resolve_threads(threads(row)));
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
    /// scene, view and resolution.
    void use_rays(const PlanRow& row) {
        const std::string dir = o_.out + "/rays/" + ray_folder_name(row);
        if (dir == state_.rays_dir) return;
        state_.rays_dir.clear();
        state_.batches.clear();
        state_.answers.clear();
        const RecordConfig config = plan_record_config(row);
        const std::vector<BatchKind> kinds = recorded_kinds(config);
        std::vector<LoadedBatch> loaded;
        try {
            loaded = load_batches(dir, kinds, state_.scene->hash);
            for (const LoadedBatch& b : loaded)
                if (b.batch.view != std::uint32_t(row.view) || b.batch.resolution != std::uint32_t(row.resolution))
                    throw InputError("recorded with another view or resolution");
        } catch (const InputError&) {
            loaded.clear();
            for (RayBatch& b : record_into(*state_.scene, *reference().accel, config, dir, o_.threads)) {
                loaded.push_back(loaded_batch(std::move(b)));
            }
        }
        for (LoadedBatch& b : loaded) state_.batches[b.batch.kind] = std::move(b);
        state_.rays_dir = dir;
    }

    /// Verifies one batch against Embree, then times it unless it mismatched; one row.
    void measure(const PlanRow& row, const BuiltAccel& built, BatchKind kind) {
        const Scene& scene = *state_.scene;
        const LoadedBatch& batch = state_.batches.at(kind);
        auto answers = state_.answers.find(kind);
        if (answers == state_.answers.end())
            answers = state_.answers
                          .emplace(kind, trace_reference(*reference().accel, batch.batch, batch.traceable, o_.threads))
                          .first;
        TraceCounters counters;
        const Tally tally =
            verify_batch(scene, ExactnessRule::for_scene(scene, o_.relative_tolerance), batch.batch, batch.traceable,
                         *built.accel, *reference().accel, answers->second, threads(row), counters,
                         built.spec.canonical());
        ResultRow out;
        if (tally.mismatches == 0) {
            out = bench_structure(scene, built, {&batch}, timer_, threads(row), context_).front();
        } else {  // a wrong answer is not timed
            out = batch_row(scene, built, batch, threads(row), context_);
            set_counters(out, built.accel->counter_support(), counters, batch.traceable.rays.size());
            out.peak_rss_bytes = double(peak_rss_bytes());
            out.status = "mismatch";
            mismatch_ = true;
        }
        out.mismatches = tally.mismatches;
        out.ties = tally.ties;
        write(out);
        fmt::print("sweep {} {} {} ({} thread{}): {} rays, {} mismatches, {} ties, {}\n", scene.name,
                   built.spec.canonical(), batch_name(kind), out.threads, out.threads == 1 ? "" : "s", batch.batch.rays.size(), tally.mismatches, tally.ties,
                   out.mrays_per_s ? fmt::format("{:.3f} Mrays/s", *out.mrays_per_s) : std::string("not timed"));
        std::fflush(stdout);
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
            out.context = context_;
            out.view = row.view;
            out.status = "failed";
            write(out);
            ++failed_;
        }
    }

    void write(const ResultRow& r) {
        csv_.write(r);
        finished_[row_key(r.scene, r.structure, r.params, r.batch, r.view, r.threads)] = r.status;
        ++written_;
    }

    const SweepOptions& o_;
    std::map<RowKey, std::string> finished_;
    TraceTimer timer_;
    ResultsCsvWriter csv_;
    RunContext context_;
    SweepState state_;
    bool mismatch_ = false;
    int failed_ = 0, written_ = 0;
};

}  // namespace

int run_sweep(const SweepOptions& o) {
    check_timing_settings({o.threads, o.repetitions, o.min_time_s});
    if (!(o.relative_tolerance >= 0) || !std::isfinite(o.relative_tolerance))
        throw InputError(fmt::format("--tolerance {} must be a number >= 0", o.relative_tolerance));
    const std::vector<PlanRow> plan = read_plan(o.plan);
    std::error_code ec;
    std::filesystem::create_directories(o.out + "/rays", ec);
    if (ec) throw InputError(fmt::format("cannot create output folder '{}': {}", o.out, ec.message()));
    const std::string results = o.out + "/results.csv";
    if (!o.resume && std::filesystem::exists(results) && std::filesystem::file_size(results) > 0)
        throw InputError(fmt::format("{} exists: rerun with --resume to continue it, or choose another --out", results));
    Sweep sweep(o, o.resume ? read_finished_rows(results) : std::map<RowKey, std::string>{});

    using clock = std::chrono::steady_clock;
    const auto start = clock::now();
    double run_seconds = 0;
    int run_rows = 0;
    for (std::size_t k = 0; k < plan.size(); ++k) {
        const PlanRow& row = plan[k];
        const std::string scene = std::filesystem::path(row.scene).filename().string();  // short for paths
        const auto t0 = clock::now();
        const bool ran = sweep.run(row);
        const double elapsed = std::chrono::duration<double>(clock::now() - start).count();
        if (!ran) {
            fmt::print(stderr, "[{}/{}] {} {}: already in {}, skipped\n", k + 1, plan.size(), scene,
                       row.accel.canonical(), results);
            continue;
        }
        run_seconds += std::chrono::duration<double>(clock::now() - t0).count();
        ++run_rows;
        const double remaining = run_seconds / run_rows * double(plan.size() - k - 1);
        fmt::print(stderr, "[{}/{}] {} {}{}: elapsed {:.1f} s, ~{:.0f} s remaining\n", k + 1, plan.size(), scene,
                   row.accel.canonical(), row.threads ? fmt::format(" ({} thread{})", row.threads, row.threads == 1 ? "" : "s") : std::string(),
                   elapsed, remaining);
    }
    fmt::print(stderr, "sweep: {} rows written to {}, {} failed{}\n", sweep.written(), results, sweep.failed(),
               sweep.any_mismatch() ? ", MISMATCHES against Embree (exit 1)" : "");
    return sweep.any_mismatch() ? 1 : 0;
}

}  // namespace lsb
