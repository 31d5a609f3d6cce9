// lsbench check: anyone's hit files (HARNESS.md, "Hit files") against Embree, ray by ray, with
// the exactness rule of 'lsbench verify'; exit 1 on a mismatch.
#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <memory>

#include "core/error.h"
#include "harness/batch_set.h"
#include "harness/built_accel.h"
#include "harness/commands/commands.h"
#include "harness/exactness.h"
#include "harness/result_rows.h"
#include "harness/results_csv.h"
#include "harness/verify_batch.h"
#include "io/scene_loader.h"
#include "rays/hit_file.h"

namespace lsb {
namespace {

Tally check_batch(const Scene& scene, const ExactnessRule& rule, const LoadedBatch& loaded,
                  const std::vector<HitRecord>& records, const Accel& reference, int threads, const std::string& who) {
    const RayBatch& batch = loaded.batch;
    const ReferenceAnswers answers = trace_reference(reference, batch, loaded.traceable, threads);
    const auto hit_of = [&](std::size_t i) { return Hit{records[i].t, records[i].prim}; };
    if (is_any_hit(batch.kind)) {
        std::vector<std::uint8_t> occluded(records.size());
        for (std::size_t i = 0; i < records.size(); ++i) occluded[i] = records[i].prim != kHitMiss;
        return compare_occluded_batch(scene, rule, batch, occluded, answers.occluded, hit_of, reference, who);
    }
    std::vector<Hit> hits(records.size());
    for (std::size_t i = 0; i < records.size(); ++i) hits[i] = hit_of(i);
    return compare_closest_batch(scene, rule, batch, hits, answers.hits, who);
}

/// The comparison CSV row of one batch's hit files: structure "hits", params the folder.
ResultRow hits_row(const Scene& scene, const CheckOptions& o, const LoadedBatch& loaded, const Tally& tally,
                   const RunContext& context) {
    ResultRow row;
    row.scene = scene.name;
    row.prims = scene.prim_count();
    row.structure = "hits";
    row.params = o.hits;
    row.batch = batch_name(loaded.batch.kind);
    row.rays = loaded.batch.rays.size();
    row.threads = resolve_threads(o.threads);
    row.context = context;
    row.view = int(loaded.batch.view);
    row.untraceable = loaded.traceable.untraceable();
    row.coherence = loaded.coherence;
    set_tally(row, tally);
    return row;
}

}  // namespace

int run_check(const CheckOptions& o) {
    if (!(o.relative_tolerance >= 0) || !std::isfinite(o.relative_tolerance))
        throw InputError(fmt::format("--tolerance {} must be a number >= 0", o.relative_tolerance));
    const std::vector<BatchKind> kinds = select_batches(o.rays, o.batches);
    for (const BatchKind kind : kinds)  // every file is there before any long work starts
        if (!std::filesystem::is_regular_file(hits_path(o.hits, kind)))
            throw InputError(fmt::format("no hit file '{}' for batch {} (write one per batch: HARNESS.md, \"Hit files\")",
                                         hits_path(o.hits, kind), batch_name(kind)));
    const Scene scene = load_scene(o.scene);
    check_batch_headers(o.rays, kinds, scene.hash);
    const ExactnessRule rule = ExactnessRule::for_scene(scene, o.relative_tolerance);
    const BuiltAccel reference = build_structure(parse_accel_spec("embree"), scene, {o.threads, 0});
    std::unique_ptr<ResultsCsvWriter> csv;
    if (!o.csv.empty()) csv = std::make_unique<ResultsCsvWriter>(o.csv);
    const RunContext context = RunContext::current();
    bool any_mismatch = false;
    for (const BatchKind kind : kinds) {
        const LoadedBatch loaded = std::move(load_batches(o.rays, {kind}, scene.hash).front());
        const std::vector<HitRecord> records = read_hits(hits_path(o.hits, kind), loaded.batch);
        const Tally tally = check_batch(scene, rule, loaded, records, *reference.accel, o.threads, o.hits);
        any_mismatch |= tally.mismatches > 0;
        fmt::print("check {} {}: {} rays, {}\n", o.hits, batch_name(kind), records.size(),
                   tally_text(tally, records.size()));
        std::fflush(stdout);
        if (csv) csv->write(hits_row(scene, o, loaded, tally, context.now()));
    }
    return any_mismatch ? 1 : 0;
}

}  // namespace lsb
