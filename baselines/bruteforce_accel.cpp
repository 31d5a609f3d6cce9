#include "baselines/bruteforce_accel.h"

#include "core/primitive.h"

namespace lsb {
namespace {

class BruteForceAccel final : public Accel {
public:
    std::string spec() const override { return "bruteforce"; }
    void build(const Scene& scene, const BuildOptions&) override { scene_ = &scene; }

    void intersect(std::span<const Ray> rays, std::span<Hit> hits, TraceCounters* counters) const override {
        const std::uint32_t n = scene_->prim_count();
        for (std::size_t i = 0; i < rays.size(); ++i) {
            const PreparedRay pr(*scene_, rays[i]);
            Hit hit;
            for (std::uint32_t p = 0; p < n; ++p) update_closest(*scene_, p, pr, hit);
            hits[i] = hit;
            if (counters) counters->prim_tests += n;
        }
    }

    void occluded(std::span<const Ray> rays, std::span<std::uint8_t> occluded, TraceCounters* counters) const override {
        const std::uint32_t n = scene_->prim_count();
        for (std::size_t i = 0; i < rays.size(); ++i) {
            const PreparedRay pr(*scene_, rays[i]);
            std::uint8_t hit = 0;
            std::uint32_t p = 0;
            float t;
            for (; p < n && !hit; ++p)
                hit = intersect_primitive(*scene_, p, pr, pr.ray.tnear, pr.ray.tfar, t) ? 1 : 0;
            occluded[i] = hit;
            if (counters) counters->prim_tests += p;
        }
    }

    MemoryReport memory() const override { return {{{"none", 0}}}; }
    CounterSupport counter_support() const override { return {false, true, false}; }

private:
    const Scene* scene_ = nullptr;
};

}  // namespace

std::unique_ptr<Accel> make_bruteforce_accel() { return std::make_unique<BruteForceAccel>(); }

}  // namespace lsb
