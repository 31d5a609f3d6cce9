#pragma once
/// The one way every structure traces a batch: the same oneTBB loop over the same chunks,
/// in an arena of a pinned thread count. Untraceable rays (NaN/Inf, zero direction,
/// tnear > tfar) are not handed to any structure; they are misses, and counted.
#include <cstdint>
#include <span>
#include <vector>

#include "core/accel.h"
#include "harness/cache_state.h"
#include "rays/batch_file.h"

namespace lsb {

/// Rays per chunk: one virtual call per chunk, small enough to balance two threads.
inline constexpr std::size_t kChunkRays = 256;

/// A batch split into the traceable rays and the indices of the others.
struct TraceableRays {
    std::vector<Ray> rays;               ///< the traceable rays, in batch order
    std::vector<std::uint32_t> index;    ///< batch index of rays[i]
    std::size_t total = 0;               ///< rays in the batch
    std::size_t untraceable() const { return total - rays.size(); }
};
TraceableRays select_traceable(std::span<const Ray> batch);

/// The coherence every chunk of a batch of this kind is traced with (Accel::intersect_chunk):
/// primary, bounceK and shadow rays are coherent (neighbours in a batch come from neighbouring
/// pixels of one view); any other kind is incoherent.
Coherence coherence_of(BatchKind kind);

/// Closest hits for the whole batch (misses for untraceable rays), in batch order whatever the
/// order of `rays.rays`. `counters` may be null (the timed pass); otherwise the counting pass
/// sums into it. Every chunk is handed over with `coherence` (incoherent: no claim).
void trace_closest(const Accel& accel, const TraceableRays& rays, int threads, std::vector<Hit>& hits,
                   TraceCounters* counters, Coherence coherence = Coherence::incoherent);
void trace_occluded(const Accel& accel, const TraceableRays& rays, int threads, std::vector<std::uint8_t>& occluded,
                    TraceCounters* counters, Coherence coherence = Coherence::incoherent);

/// Same as above on the traceable rays only, without scattering: what the timed pass runs.
void trace_closest_compact(const Accel& accel, std::span<const Ray> rays, int threads, std::span<Hit> hits,
                           TraceCounters* counters, Coherence coherence = Coherence::incoherent);
void trace_occluded_compact(const Accel& accel, std::span<const Ray> rays, int threads,
                            std::span<std::uint8_t> occluded, TraceCounters* counters,
                            Coherence coherence = Coherence::incoherent);

/// The counting pass: untimed traces of the traceable `rays` of a batch of `kind`, with counters
/// (closest hits or occlusion, as the kind asks), for the rows' cost per ray. Warm: the simulated
/// caches (core/cache_sim.h) start empty, one trace warms them, a second counts (the steady state
/// of the timed loop). Cold: one trace, chunk after chunk on the calling thread, with the caches
/// emptied before each chunk, as 'bench --cold' times it.
TraceCounters count_trace(const Accel& accel, std::span<const Ray> rays, BatchKind kind, int threads,
                          CacheState cache = CacheState::warm);
/// The counting half of count_trace: after a trace that warmed the current counting pass's
/// caches (warm), or on caches emptied per chunk (cold).
TraceCounters count_after_warm_up(const Accel& accel, std::span<const Ray> rays, BatchKind kind, int threads,
                                  CacheState cache);

/// The thread count a request of `threads` means (0: all hardware threads).
int resolve_threads(int threads);

/// Builds the structure inside an arena of `options.threads` threads.
void build_accel(Accel& accel, const Scene& scene, const BuildOptions& options);

}  // namespace lsb
