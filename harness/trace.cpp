#include "harness/trace.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <map>
#include <memory>
#include <mutex>
#include <thread>

#include "core/cache_sim.h"
#include "core/fp_state.h"

namespace lsb {
int resolve_threads(int threads) { return threads > 0 ? threads : int(std::thread::hardware_concurrency()); }

namespace {

/// One arena per thread count, made on first use and kept: constructing an arena and waking
/// its workers on every trace costs tens of microseconds, as much as tracing a small batch.
tbb::task_arena& arena_for(int threads) {
    static std::mutex mutex;
    static std::map<int, std::unique_ptr<tbb::task_arena>> arenas;
    const std::lock_guard<std::mutex> lock(mutex);
    std::unique_ptr<tbb::task_arena>& arena = arenas[threads];
    if (!arena) arena = std::make_unique<tbb::task_arena>(threads);
    return *arena;
}

/// Runs body(begin, end, counters) over fixed chunks; per-chunk counters are summed in chunk
/// order so that the totals do not depend on scheduling.
template <class Body>
void for_each_chunk(std::size_t count, int threads, TraceCounters* counters, Body body) {
    const std::size_t chunks = (count + kChunkRays - 1) / kChunkRays;
    std::vector<TraceCounters> per_chunk(counters ? chunks : 0);
    arena_for(resolve_threads(threads)).execute([&] {
        tbb::parallel_for(
            tbb::blocked_range<std::size_t>(0, chunks, 1),
            [&](const tbb::blocked_range<std::size_t>& r) {
                const DenormalsFlushed fp;  // core/fp_state.h: every structure alike
                for (std::size_t c = r.begin(); c != r.end(); ++c) {
                    const std::size_t b = c * kChunkRays, e = std::min(count, b + kChunkRays);
                    body(b, e, counters ? &per_chunk[c] : nullptr);
                }
            },
            tbb::simple_partitioner());
    });
    if (counters)
        for (const auto& c : per_chunk) *counters += c;
}

}  // namespace

TraceableRays select_traceable(std::span<const Ray> batch) {
    TraceableRays out;
    out.total = batch.size();
    out.rays.reserve(batch.size());
    out.index.reserve(batch.size());
    for (std::size_t i = 0; i < batch.size(); ++i) {
        if (!is_traceable(batch[i])) continue;
        out.rays.push_back(batch[i]);
        out.index.push_back(std::uint32_t(i));
    }
    return out;
}

Coherence coherence_of(BatchKind kind) { return is_paper_kind(kind) ? Coherence::coherent : Coherence::incoherent; }

void trace_closest_compact(const Accel& accel, std::span<const Ray> rays, int threads, std::span<Hit> hits,
                           TraceCounters* counters, Coherence coherence) {
    for_each_chunk(rays.size(), threads, counters, [&](std::size_t b, std::size_t e, TraceCounters* c) {
        accel.intersect_chunk(rays.subspan(b, e - b), hits.subspan(b, e - b), c, coherence);
    });
}

void trace_occluded_compact(const Accel& accel, std::span<const Ray> rays, int threads,
                            std::span<std::uint8_t> occluded, TraceCounters* counters, Coherence coherence) {
    for_each_chunk(rays.size(), threads, counters, [&](std::size_t b, std::size_t e, TraceCounters* c) {
        accel.occluded_chunk(rays.subspan(b, e - b), occluded.subspan(b, e - b), c, coherence);
    });
}

void trace_closest(const Accel& accel, const TraceableRays& rays, int threads, std::vector<Hit>& hits,
                   TraceCounters* counters, Coherence coherence) {
    std::vector<Hit> compact(rays.rays.size());
    trace_closest_compact(accel, rays.rays, threads, compact, counters, coherence);
    hits.assign(rays.total, Hit{});
    for (std::size_t i = 0; i < compact.size(); ++i) hits[rays.index[i]] = compact[i];
}

void trace_occluded(const Accel& accel, const TraceableRays& rays, int threads, std::vector<std::uint8_t>& occluded,
                    TraceCounters* counters, Coherence coherence) {
    std::vector<std::uint8_t> compact(rays.rays.size());
    trace_occluded_compact(accel, rays.rays, threads, compact, counters, coherence);
    occluded.assign(rays.total, 0);
    for (std::size_t i = 0; i < compact.size(); ++i) occluded[rays.index[i]] = compact[i];
}

void build_accel(Accel& accel, const Scene& scene, const BuildOptions& options) {
    tbb::task_arena arena(resolve_threads(options.threads));
    arena.execute([&] { accel.build(scene, options); });
}

namespace {
void trace_counting(const Accel& accel, std::span<const Ray> rays, BatchKind kind, int threads, TraceCounters& c) {
    if (is_any_hit(kind)) {
        std::vector<std::uint8_t> occluded(rays.size());
        trace_occluded_compact(accel, rays, threads, occluded, &c, coherence_of(kind));
    } else {
        std::vector<Hit> hits(rays.size());
        trace_closest_compact(accel, rays, threads, hits, &c, coherence_of(kind));
    }
}
}  // namespace

TraceCounters count_after_warm_up(const Accel& accel, std::span<const Ray> rays, BatchKind kind, int threads,
                                  CacheState cache) {
    TraceCounters counters;
    if (cache == CacheState::warm) {
        trace_counting(accel, rays, kind, threads, counters);
        return counters;
    }
    for (std::size_t b = 0; b < rays.size(); b += kChunkRays) {  // one chunk per pass, in order
        begin_counting_pass();
        trace_counting(accel, rays.subspan(b, std::min(kChunkRays, rays.size() - b)), kind, 1, counters);
    }
    return counters;
}

TraceCounters count_trace(const Accel& accel, std::span<const Ray> rays, BatchKind kind, int threads, CacheState cache) {
    begin_counting_pass();
    if (cache == CacheState::warm) {
        TraceCounters warm_up;
        trace_counting(accel, rays, kind, threads, warm_up);
    }
    return count_after_warm_up(accel, rays, kind, threads, cache);
}

}  // namespace lsb
