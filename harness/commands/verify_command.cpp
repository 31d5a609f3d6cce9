// lsbench verify: every ray of every batch against Embree (HARNESS.md, "Exactness").
#include <fmt/format.h>

#include <cmath>
#include <memory>

#include "core/error.h"
#include "core/units.h"
#include "harness/batch_set.h"
#include "harness/built_accel.h"
#include "harness/commands/commands.h"
#include "harness/exactness.h"
#include "harness/result_rows.h"
#include "harness/results_csv.h"
#include "harness/trace.h"
#include "harness/verify_batch.h"
#include "io/scene_loader.h"

namespace lsb {

int run_verify(const VerifyOptions& o) {
    if (o.accels.empty()) throw InputError("verify needs at least one --accel");
    if (!(o.relative_tolerance >= 0) || !std::isfinite(o.relative_tolerance))
        throw InputError(fmt::format("--tolerance {} must be a number >= 0", o.relative_tolerance));
    std::vector<AccelSpec> specs;
    for (const auto& a : o.accels) specs.push_back(parse_accel_spec(a));
    const std::vector<BatchKind> kinds = select_batches(o.rays, o.batches);
    std::unique_ptr<ResultsCsvWriter> csv;
    if (!o.csv.empty()) csv = std::make_unique<ResultsCsvWriter>(o.csv);

    const Scene scene = load_scene(o.scene);
    check_batch_headers(o.rays, kinds, scene.hash);
    const ExactnessRule rule = ExactnessRule::for_scene(scene, o.relative_tolerance);
    const BuildOptions options{o.threads, o.memory_budget_bytes};
    const RunContext context = RunContext::current();
    // The reference keeps the default budget: --memory-budget is for the structures under test.
    const BuiltAccel reference = build_structure(parse_accel_spec("embree"), scene, {o.threads, 0});
    std::vector<BuiltAccel> built;
    for (const auto& s : specs) {
        built.push_back(build_structure(s, scene, options));
        fmt::print(stderr, "built {} in {:.2f} s, {}\n", s.canonical(), built.back().build_s,
                   format_bytes(built.back().accel->memory().total()));
    }

    for (const BuiltAccel& b : built)
        for (BatchKind kind : kinds) check_answerable(*b.accel, b.spec.canonical(), kind);

    bool any_mismatch = false;
    for (BatchKind kind : kinds) {  // one batch in memory at a time
        const LoadedBatch loaded = std::move(load_batches(o.rays, {kind}, scene.hash).front());
        const RayBatch& batch = loaded.batch;
        const ReferenceAnswers answers = trace_reference(*reference.accel, batch, loaded.traceable, o.threads);
        for (const BuiltAccel& b : built) {
            TraceCounters counters;
            const std::string who = b.spec.canonical();
            const Tally tally = verify_batch(scene, rule, batch, loaded.traceable, *b.accel, *reference.accel, answers,
                                             o.threads, counters, who);
            any_mismatch |= tally.mismatches > 0;
            fmt::print("verify {} {}: {} rays, {}\n", who, batch_name(batch.kind), batch.rays.size(),
                       tally_text(tally, batch.rays.size()));
            std::fflush(stdout);
            if (!csv) continue;
            ResultRow row = batch_row(scene, b, loaded, o.threads, context.now());
            set_counters(row, b.accel->counter_support(), counters, loaded.traceable.rays.size());
            set_tally(row, tally);
            csv->write(row);
        }
    }
    return any_mismatch ? 1 : 0;
}

}  // namespace lsb
