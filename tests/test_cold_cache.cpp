// Cold caches (harness/cache_state.h; HARNESS.md, "Cold caches"): the eviction buffer is larger
// than the last-level cache, an eviction writes every line of all of it, and a cold trace
// evicts before each chunk it times.
#include <gtest/gtest.h>

#include <cstdint>
#include <span>
#include <vector>

#include "core/accel.h"
#include "harness/cache_state.h"
#include "harness/trace.h"

namespace {

using namespace lsb;

constexpr std::size_t kLineWords = 64 / sizeof(std::uint64_t);

/// Lines of the buffer that do not hold what eviction `round` writes (round + the word's index).
std::size_t stale_lines(std::span<const std::uint64_t> words, std::uint64_t round) {
    std::size_t stale = 0;
    for (std::size_t i = 0; i < words.size(); i += kLineWords) stale += words[i] != round + i;
    return stale;
}

/// Records, per chunk traced, the lines the evictor's last round left stale.
class EvictionProbe final : public Accel {
public:
    explicit EvictionProbe(const CacheEvictor& evictor) : evictor_(evictor) {}
    std::string spec() const override { return "eviction-probe"; }
    void build(const Scene&, const BuildOptions&) override {}
    void intersect(std::span<const Ray>, std::span<Hit> hits, TraceCounters*) const override {
        record();
        for (Hit& h : hits) h = Hit{};
    }
    void occluded(std::span<const Ray>, std::span<std::uint8_t> flags, TraceCounters*) const override {
        record();
        for (auto& f : flags) f = 0;
    }
    MemoryReport memory() const override { return {}; }

    mutable std::vector<std::size_t> stale;  ///< per chunk, against the round of that chunk

private:
    void record() const { stale.push_back(stale_lines(evictor_.words(), stale.size() + 1)); }
    const CacheEvictor& evictor_;
};

TEST(ColdCache, TheBufferIsTwiceTheLargestCacheAndAtLeast64MiB) {
    const CacheEvictor evictor;
    EXPECT_EQ(evictor.words().size_bytes(), eviction_bytes());
    EXPECT_GE(eviction_bytes(), std::size_t(64) << 20);
}

TEST(ColdCache, AnEvictionWritesEveryLineOfTheWholeBuffer) {
    CacheEvictor evictor;
    const std::span<const std::uint64_t> words = evictor.words();
    ASSERT_GT(words.size(), kLineWords);
    const std::size_t last = (words.size() - 1) / kLineWords * kLineWords;  // the last line's first word
    for (std::uint64_t round = 1; round <= 2; ++round) {
        evictor.evict();
        EXPECT_EQ(stale_lines(words, round), 0u) << "eviction " << round << " of " << words.size_bytes() << " bytes";
        EXPECT_EQ(words[last], round + last) << "the last line, eviction " << round;
    }
}

TEST(ColdCache, ATraceEvictsTheWholeBufferBeforeEachChunk) {
    CacheEvictor evictor;
    EvictionProbe probe(evictor);
    const std::vector<Ray> rays(3 * kChunkRays + 5, Ray{{0, 0, 0}, 0.0f, {0, 0, 1}, 1.0f});
    EXPECT_GE(trace_cold(probe, rays, BatchKind::primary, evictor), 0.0);
    EXPECT_EQ(probe.stale, std::vector<std::size_t>(4, 0)) << "4 chunks, each after an eviction of its own";
    probe.stale.clear();
    CacheEvictor again;
    EvictionProbe shadows(again);
    EXPECT_GE(trace_cold(shadows, rays, BatchKind::shadow, again), 0.0);
    EXPECT_EQ(shadows.stale, std::vector<std::size_t>(4, 0)) << "any-hit batches too";
}

}  // namespace
