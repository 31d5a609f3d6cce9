// Every traced chunk runs with FTZ and DAZ (core/fp_state.h), for every structure alike, warm and
// cold, and the caller's floating-point state is what it was after the trace.
#include <gtest/gtest.h>

#include <atomic>
#include <vector>

#include "core/accel.h"
#include "core/fp_state.h"
#include "harness/cache_state.h"
#include "harness/trace.h"

namespace {

using namespace lsb;

/// Records, per chunk, whether the thread tracing it flushed denormals.
class FpProbe final : public Accel {
public:
    std::string spec() const override { return "probe"; }
    void build(const Scene&, const BuildOptions&) override {}
    void intersect(std::span<const Ray> rays, std::span<Hit> hits, TraceCounters*) const override {
        record();
        for (std::size_t i = 0; i < rays.size(); ++i) hits[i] = Hit{};
    }
    void occluded(std::span<const Ray>, std::span<std::uint8_t> flags, TraceCounters*) const override {
        record();
        for (auto& f : flags) f = 0;
    }
    MemoryReport memory() const override { return {}; }

    mutable std::atomic<int> chunks{0}, flushed{0};

private:
    void record() const {
        ++chunks;
        flushed += denormals_flushed();
    }
};

std::vector<Ray> some_rays(std::size_t n) {
    std::vector<Ray> rays(n);
    for (auto& r : rays) r = Ray{{0, 0, 0}, 0.0f, {0, 0, 1}, 1.0f};
    return rays;
}

TEST(FpState, EveryChunkIsTracedWithDenormalsFlushedAndTheCallersStateIsKept) {
    const unsigned before = _mm_getcsr();
    ASSERT_FALSE(denormals_flushed()) << "the test starts in the default state";
    const std::vector<Ray> rays = some_rays(5 * kChunkRays + 3);
    FpProbe probe;
    std::vector<Hit> hits(rays.size());
    std::vector<std::uint8_t> occluded(rays.size());
    trace_closest_compact(probe, rays, 2, hits, nullptr);
    trace_occluded_compact(probe, rays, 2, occluded, nullptr);
    count_trace(probe, rays, BatchKind::primary, 2);
    count_trace(probe, rays, BatchKind::shadow, 1, CacheState::cold);
    EXPECT_EQ(probe.chunks.load(), 6 * 5);  // 6 chunks per trace; count_trace warm traces twice
    EXPECT_EQ(probe.flushed.load(), probe.chunks.load());
    EXPECT_EQ(_mm_getcsr(), before) << "the calling thread's MXCSR is restored";
}

TEST(FpState, ColdTracesFlushDenormalsToo) {
    const std::vector<Ray> rays = some_rays(2 * kChunkRays);
    FpProbe probe;
    CacheEvictor evictor;
    const unsigned before = _mm_getcsr();
    EXPECT_GE(trace_cold(probe, rays, BatchKind::primary, evictor), 0.0);
    EXPECT_EQ(probe.chunks.load(), 2);
    EXPECT_EQ(probe.flushed.load(), 2);
    EXPECT_EQ(_mm_getcsr(), before);
}

TEST(FpState, TheGuardSetsBothBitsAndRestores) {
    const unsigned before = _mm_getcsr();
    {
        const DenormalsFlushed fp;
        EXPECT_TRUE(denormals_flushed());
        // A denormal input reads as zero, a denormal result is flushed to zero.
        volatile float tiny = 1e-40f;
        volatile float product = tiny * 1.0f;
        EXPECT_EQ(product, 0.0f);
    }
    EXPECT_EQ(_mm_getcsr(), before);
    volatile float tiny = 1e-40f;
    volatile float product = tiny * 1.0f;
    EXPECT_GT(product, 0.0f) << "outside the guard denormals are kept";
}

}  // namespace
