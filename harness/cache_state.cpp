#include "harness/cache_state.h"

#include <algorithm>
#include <chrono>
#include <fstream>

#include "core/error.h"
#include "core/fp_state.h"
#include "harness/trace.h"

namespace lsb {

CacheState parse_cache_state(const std::string& name) {
    if (name == "warm") return CacheState::warm;
    if (name == "cold") return CacheState::cold;
    throw InputError("cache state '" + name + "' is neither warm nor cold");
}

std::string cache_state_name(CacheState state) { return state == CacheState::cold ? "cold" : "warm"; }

namespace {
/// The largest cache of CPU 0 in bytes from sysfs (one instance: sysconf's L3 is the package's
/// sum on some CPUs, 8 times this VM's 32 MiB); 0 when sysfs says nothing.
std::size_t largest_cache_bytes() {
    std::size_t largest = 0;
    for (int index = 0; index < 8; ++index) {
        std::ifstream in("/sys/devices/system/cpu/cpu0/cache/index" + std::to_string(index) + "/size");
        std::size_t size = 0;
        char unit = 0;
        if (!(in >> size)) continue;
        in >> unit;
        largest = std::max(largest, size << (unit == 'K' ? 10 : unit == 'M' ? 20 : 0));
    }
    return largest;
}
}  // namespace

std::size_t eviction_bytes() { return std::max<std::size_t>(2 * largest_cache_bytes(), std::size_t(64) << 20); }

CacheEvictor::CacheEvictor() : buffer_(eviction_bytes() / sizeof(std::uint64_t), 0) {}

void CacheEvictor::evict() {
    // A new value each time, through a volatile pointer: no store can be elided or merged.
    ++round_;
    volatile std::uint64_t* words = buffer_.data();
    constexpr std::size_t kLineWords = 64 / sizeof(std::uint64_t);
    for (std::size_t i = 0; i < buffer_.size(); i += kLineWords) words[i] = round_ + i;
}

double trace_cold(const Accel& accel, std::span<const Ray> rays, BatchKind kind, CacheEvictor& evictor) {
    using clock = std::chrono::steady_clock;
    const Coherence coherence = coherence_of(kind);
    std::vector<Hit> hits(kChunkRays);
    std::vector<std::uint8_t> occluded(kChunkRays);
    clock::duration traced{};
    const DenormalsFlushed fp;  // as every other trace (core/fp_state.h)
    for (std::size_t b = 0; b < rays.size(); b += kChunkRays) {
        const std::size_t n = std::min(kChunkRays, rays.size() - b);
        evictor.evict();
        const auto t0 = clock::now();
        if (is_any_hit(kind)) accel.occluded_chunk(rays.subspan(b, n), std::span(occluded).first(n), nullptr, coherence);
        else accel.intersect_chunk(rays.subspan(b, n), std::span(hits).first(n), nullptr, coherence);
        traced += clock::now() - t0;
    }
    return std::chrono::duration<double>(traced).count();
}

}  // namespace lsb
