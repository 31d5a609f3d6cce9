#pragma once
/// The cache state a batch is timed in ('lsbench bench --cold', a plan's cache column): warm,
/// the steady state of tracing the batch over and over, or cold, every chunk of rays started
/// after a buffer larger than the last-level cache was written, so that the structure comes from
/// memory. Only the chunks are timed.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/accel.h"
#include "rays/batch_file.h"

namespace lsb {

enum class CacheState { warm, cold };

/// "warm" or "cold"; throws InputError naming both for anything else.
CacheState parse_cache_state(const std::string& name);
std::string cache_state_name(CacheState state);

/// Bytes written between cold chunks: twice the largest cache of CPU 0 (sysfs), at least 64 MiB.
std::size_t eviction_bytes();

/// A buffer of eviction_bytes() that evict() writes through, one word per 64-byte line.
class CacheEvictor {
public:
    CacheEvictor();
    void evict();
    /// The buffer as the last evict() left it (tests: every line of all of it written).
    std::span<const std::uint64_t> words() const { return buffer_; }

private:
    std::vector<std::uint64_t> buffer_;
    std::uint64_t round_ = 0;
};

/// Traces the rays of a batch of `kind` chunk by chunk (kChunkRays) on the calling thread,
/// evicting before each chunk, and returns the seconds spent inside the chunks only.
double trace_cold(const Accel& accel, std::span<const Ray> rays, BatchKind kind, CacheEvictor& evictor);

}  // namespace lsb
