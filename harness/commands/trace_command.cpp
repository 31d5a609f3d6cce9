// lsbench trace: one structure's answers to every batch, written as hit files (HARNESS.md,
// "Hit files"), so that `lsbench check` and outside tools can read them.
#include <fmt/format.h>

#include <filesystem>

#include "core/error.h"
#include "harness/batch_set.h"
#include "harness/built_accel.h"
#include "harness/commands/commands.h"
#include "harness/trace.h"
#include "io/scene_loader.h"
#include "rays/hit_file.h"

namespace lsb {
namespace {

/// The structure's answers in batch order: closest hits, or for any-hit batches the closest
/// hit of each occluded ray as its occluder (a miss where nothing blocks).
std::vector<HitRecord> answers_of(const Accel& accel, const LoadedBatch& loaded, int threads) {
    const BatchKind kind = loaded.batch.kind;
    std::vector<Hit> hits;
    trace_closest(accel, loaded.traceable, threads, hits, nullptr, coherence_of(kind));
    std::vector<std::uint8_t> occluded;
    if (is_any_hit(kind)) trace_occluded(accel, loaded.traceable, threads, occluded, nullptr, coherence_of(kind));
    std::vector<HitRecord> records(hits.size());
    for (std::size_t i = 0; i < hits.size(); ++i) {
        const bool answered = is_any_hit(kind) ? occluded[i] != 0 : hits[i].found();
        if (!answered) continue;
        if (!hits[i].found())  // an exact structure's occluded ray has a closest hit in range
            throw std::logic_error(fmt::format("ray {} is occluded but has no closest hit", i));
        records[i] = {hits[i].t, hits[i].prim};
    }
    return records;
}

}  // namespace

int run_trace(const TraceOptions& o) {
    const AccelSpec spec = parse_accel_spec(o.accel);
    const std::vector<BatchKind> kinds = select_batches(o.rays, o.batches);
    const Scene scene = load_scene(o.scene);
    check_batch_headers(o.rays, kinds, scene.hash);
    const BuiltAccel built = build_structure(spec, scene, {o.threads, o.memory_budget_bytes});
    const std::string who = spec.canonical();
    if (built.accel->approximate())
        throw InputError(fmt::format("{} answers approximately; 'lsbench trace' writes exact answers only", who));
    std::error_code ec;
    std::filesystem::create_directories(o.out, ec);
    if (ec) throw InputError(fmt::format("cannot create '{}': {}", o.out, ec.message()));
    for (const BatchKind kind : kinds) {  // one batch in memory at a time
        const LoadedBatch loaded = std::move(load_batches(o.rays, {kind}, scene.hash).front());
        const std::vector<HitRecord> records = answers_of(*built.accel, loaded, o.threads);
        const std::string path = hits_path(o.out, kind);
        write_hits(path, loaded.batch, records);
        std::size_t answered = 0;
        for (const HitRecord& r : records) answered += r.prim != kHitMiss;
        fmt::print("trace {} {}: {} rays, {} {}, written to {}\n", who, batch_name(kind), records.size(), answered,
                   is_any_hit(kind) ? "occluded" : "hits", path);
    }
    return 0;
}

}  // namespace lsb
