// lsbench update: structures that follow moving primitives in place (Accel::updatable), step
// by step against a full rebuild of the same structure and of Embree. Every step checks every
// ray of every batch against the rebuilt Embree (the exactness rule) and against the rebuilt
// structure itself (bit for bit); after the last step the updated and the rebuilt structure
// are timed in interleaved rounds.
#include <fmt/format.h>

#include <chrono>
#include <cstring>
#include <memory>

#include "core/error.h"
#include "core/units.h"
#include "harness/batch_set.h"
#include "harness/built_accel.h"
#include "harness/commands/commands.h"
#include "harness/exactness.h"
#include "harness/result_rows.h"
#include "harness/results_csv.h"
#include "harness/scene_motion.h"
#include "harness/trace.h"
#include "harness/trace_timer.h"
#include "harness/verify_batch.h"
#include "io/scene_loader.h"

namespace lsb {
namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

bool is_in_house(const AccelSpec& spec) { return spec.name != "embree"; }

/// The arguments, checked before any work starts.
struct CheckedUpdate {
    std::vector<AccelSpec> specs;
    TimingSettings timing;
    std::vector<BatchKind> kinds;
};

CheckedUpdate check_update_options(const UpdateOptions& o) {
    if (o.accels.empty()) throw InputError("update needs at least one --accel");
    if (o.steps < 1 || o.steps > 1000) throw InputError(fmt::format("--steps {} is out of range (1..1000)", o.steps));
    if (!(o.relative_tolerance >= 0) || !std::isfinite(o.relative_tolerance))
        throw InputError(fmt::format("--tolerance {} must be a number >= 0", o.relative_tolerance));
    motion_kind(o.motion);  // throws for an unknown one
    CheckedUpdate c;
    for (const auto& a : o.accels) c.specs.push_back(parse_accel_spec(a));
    c.timing = {o.threads, o.repetitions, o.min_time_s, true};
    check_timing_settings(c.timing);
    c.kinds = select_batches(o.rays, o.batches);
    return c;
}

/// The wall clock of each structure's remove and insert in one step.
struct StepTimes {
    std::vector<double> remove_s, insert_s;
};

/// Embree rebuilt over the moved scene, and its answers for every batch: a step's reference.
struct StepReference {
    BuiltAccel embree;
    std::vector<ReferenceAnswers> answers;
};

/// One run of 'lsbench update': the scene and its moving band, the batches (recorded on the
/// scene as loaded, traced on it as it moves) and the structures that follow it.
class Update {
public:
    Update(const UpdateOptions& o, const CheckedUpdate& checked)
        : o_(o), csv_(o.csv.empty() ? nullptr : std::make_unique<UpdateCsvWriter>(o.csv)),
          scene_(load_scene(o.scene)), motion_(select_motion(scene_, o.move_fraction, motion_kind(o.motion))),
          batches_(load_batches(o.rays, checked.kinds, scene_.hash)),
          options_{o.threads, o.memory_budget_bytes, motion_room(scene_, motion_)},
          context_(RunContext::current()), threads_(resolve_threads(o.threads)) {
        for (const AccelSpec& s : checked.specs) {
            updated_.push_back(build_structure(s, scene_, options_));
            const Accel& a = *updated_.back().accel;
            if (!a.updatable())
                throw InputError("structure '" + s.canonical() +
                                 "' does not update in place (updatable: linespace:...,count=1, ntree:...,dense=1, "
                                 "embree:refit=1)");
            for (BatchKind kind : checked.kinds) check_answerable(a, s.canonical(), kind);
        }
    }

    void print_plan() const {
        const double moved = double(motion_.prims.size()) / scene_.prim_count();
        fmt::print("update {}: {} of {} primitives ({:.2f} %) move ({}: {}) and back, {} steps, {} thread{}\n",
                   scene_.name, motion_.prims.size(), scene_.prim_count(), 100.0 * moved, o_.motion, motion_text(),
                   o_.steps, threads_, threads_ == 1 ? "" : "s");
        std::fflush(stdout);
    }

    /// Step `step`: moves the band, updates every structure in place and checks it against
    /// Embree and against its own rebuild; one row per structure.
    void run_step(int step) {
        const StepTimes times = move(step);
        const StepReference reference = reference_of_moved_scene();
        for (std::size_t i = 0; i < updated_.size(); ++i) check_structure(step, i, times, reference);
    }

    /// Throughput after the last step: each updated structure and its rebuild, in rounds.
    void time_after_steps(const TimingSettings& timing) {
        TraceTimer timer(timing);
        for (const BuiltAccel& u : updated_) time_structure(timer, u);
    }

    bool failed() const { return failed_; }

private:
    std::string motion_text() const {
        switch (motion_.kind) {
            case MotionKind::rotate: return fmt::format("5 degrees about its centre, from {} towards {}", "xyz"[motion_.axis], "xyz"[(motion_.axis + 1) % 3]);
            case MotionKind::scale: return "by 1.1 from its centre";
            default: return fmt::format("by {:.4g} along {}", motion_.offset, "xyz"[motion_.axis]);
        }
    }

    /// Removes the band from every structure, moves it, inserts it again, timing both.
    StepTimes move(int step) {
        StepTimes t;
        for (BuiltAccel& b : updated_) {
            const auto start = std::chrono::steady_clock::now();
            b.accel->remove(motion_.prims);
            t.remove_s.push_back(seconds_since(start));
        }
        apply_motion(scene_, motion_, step);
        for (BuiltAccel& b : updated_) {
            const auto start = std::chrono::steady_clock::now();
            b.accel->insert(motion_.prims);
            t.insert_s.push_back(seconds_since(start));
        }
        return t;
    }

    StepReference reference_of_moved_scene() const {
        StepReference r{build_structure(parse_accel_spec("embree"), scene_, {o_.threads, 0}), {}};
        for (const LoadedBatch& b : batches_)
            r.answers.push_back(trace_reference(*r.embree.accel, b.batch, b.traceable, o_.threads));
        return r;
    }

    /// The step's row of updated structure `i`: its times, memory, and every batch verified.
    void check_structure(int step, std::size_t i, const StepTimes& times, const StepReference& reference) {
        const BuiltAccel& u = updated_[i];
        const BuiltAccel rebuilt = build_structure(u.spec, scene_, options_);
        UpdateRow r = row_of(u, step);
        r.remove_s = times.remove_s[i], r.insert_s = times.insert_s[i], r.rebuild_s = rebuilt.build_s;
        r.embree_rebuild_s = reference.embree.build_s;
        r.memory_bytes = double(u.accel->memory().total());
        r.rebuilt_memory_bytes = double(rebuilt.accel->memory().total());
        verify_batches(r, u, *rebuilt.accel, reference);
        // In-house structures must answer as their rebuild does; Embree's refitted BVH may
        // break ties otherwise.
        const bool bad = *r.mismatches > 0 || (is_in_house(u.spec) && *r.rebuild_differences > 0);
        if (bad) r.status = "mismatch";
        failed_ |= bad;
        print_step(r, u.spec.canonical());
        write(r);
    }

    /// Sums over every batch the mismatches and ties against Embree (the exactness rule) and
    /// the rays answered otherwise than by the rebuild.
    void verify_batches(UpdateRow& r, const BuiltAccel& u, const Accel& rebuilt, const StepReference& reference) const {
        const ExactnessRule rule = ExactnessRule::for_scene(scene_, o_.relative_tolerance);
        r.mismatches = r.ties = r.rebuild_differences = 0;
        for (std::size_t k = 0; k < batches_.size(); ++k) {
            const LoadedBatch& b = batches_[k];
            TraceCounters counters;
            const Tally t = verify_batch(scene_, rule, b.batch, b.traceable, *u.accel, *reference.embree.accel,
                                         reference.answers[k], o_.threads, counters, u.spec.canonical());
            *r.mismatches += t.mismatches, *r.ties += t.ties;
            *r.rebuild_differences += answer_differences(rebuilt, *u.accel, b, o_.threads);
            r.rays += b.batch.rays.size();
        }
    }

    void print_step(const UpdateRow& r, const std::string& structure) const {
        const double update = *r.remove_s + *r.insert_s;
        fmt::print("step {} {}: update {:.3f} ms (remove {:.3f}, insert {:.3f}), rebuild {:.3f} ms ({:.1f}x), "
                   "Embree rebuild {:.3f} ms; {} rays, {} mismatches, {} ties, {} differ from the rebuild; "
                   "memory {} (rebuilt {})\n",
                   r.step, structure, 1e3 * update, 1e3 * *r.remove_s, 1e3 * *r.insert_s, 1e3 * *r.rebuild_s,
                   update > 0 ? *r.rebuild_s / update : 0.0, 1e3 * *r.embree_rebuild_s, r.rays, *r.mismatches,
                   *r.ties, *r.rebuild_differences, format_bytes(std::uint64_t(*r.memory_bytes)),
                   format_bytes(std::uint64_t(*r.rebuilt_memory_bytes)));
        std::fflush(stdout);
    }

    /// Times updated structure `u` against its rebuild on every batch, in rounds: one row per batch.
    void time_structure(TraceTimer& timer, const BuiltAccel& u) {
        const BuiltAccel rebuilt = build_structure(u.spec, scene_, options_);
        std::vector<TimedTrace> traces;
        for (const LoadedBatch& b : batches_) {
            const std::string name = benchmark_name(scene_.name, u.spec, b.batch.kind);
            traces.push_back({name + "/updated", u.accel.get(), &b, {}, -1, {}});
            traces.push_back({name + "/rebuilt", rebuilt.accel.get(), &b, {}, -1, {}});
        }
        const std::vector<std::optional<Throughput>> rates = timer.time(traces);
        for (std::size_t k = 0; k < batches_.size(); ++k) {
            UpdateRow r = row_of(u, o_.steps);
            r.batch = batch_name(batches_[k].batch.kind);
            r.rays = batches_[k].batch.rays.size();
            if (rates[2 * k]) r.mrays_per_s = rates[2 * k]->median;
            if (rates[2 * k + 1]) r.rebuilt_mrays_per_s = rates[2 * k + 1]->median;
            fmt::print("after {} steps {} {}: {:.2f} Mrays/s updated, {:.2f} rebuilt (medians of {} rounds)\n",
                       o_.steps, u.spec.canonical(), r.batch, r.mrays_per_s.value_or(0),
                       r.rebuilt_mrays_per_s.value_or(0), o_.repetitions);
            std::fflush(stdout);
            write(r);
        }
    }

    /// A row of structure `b` at `step` with the fields every row of the run shares.
    UpdateRow row_of(const BuiltAccel& b, int step) const {
        UpdateRow r;
        r.scene = scene_.name;
        r.prims = scene_.prim_count();
        r.structure = b.spec.name;
        r.params = params_of(b.spec);
        r.accel_settings = row_settings(*b.accel);
        r.threads = threads_;
        r.step = step;
        r.move_fraction = o_.move_fraction;
        r.motion = o_.motion;
        r.moved_prims = motion_.prims.size();
        r.context = context_;
        return r;
    }

    void write(const UpdateRow& r) {
        if (csv_) csv_->write(r);
    }

    const UpdateOptions& o_;
    std::unique_ptr<UpdateCsvWriter> csv_;
    Scene scene_;
    const SceneMotion motion_;
    const std::vector<LoadedBatch> batches_;
    const BuildOptions options_;
    const RunContext context_;
    const int threads_;
    std::vector<BuiltAccel> updated_;
    bool failed_ = false;
};

}  // namespace

int run_update(const UpdateOptions& o) {
    const CheckedUpdate checked = check_update_options(o);
    Update update(o, checked);
    update.print_plan();
    for (int step = 1; step <= o.steps; ++step) update.run_step(step);
    update.time_after_steps(checked.timing);
    return update.failed() ? 1 : 0;
}

}  // namespace lsb
