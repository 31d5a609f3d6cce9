// `grid[:res=R]`: the Accel wrapper around UniformGrid, its builder and its 3D-DDA.
#include "baselines/grid_accel.h"

#include <stdexcept>
#include <string>

#include "baselines/grid.h"
#include "baselines/grid_builder.h"
#include "baselines/grid_traversal.h"
#include "core/error.h"

namespace lsb {
namespace {

class GridAccel final : public Accel {
public:
    explicit GridAccel(int res) : res_(res) {}

    /// The argument it was made from: res=0 stays "res=0" (the resolution it picked is in
    /// the memory report's part names).
    std::string spec() const override { return "grid:res=" + std::to_string(res_); }

    void build(const Scene& scene, const BuildOptions& options) override {
        scene_ = &scene;
        const int res = res_ > 0 ? res_ : auto_grid_resolution(scene.prim_count());
        grid_ = build_uniform_grid(scene, res, options);
    }

    void intersect(std::span<const Ray> rays, std::span<Hit> hits, TraceCounters* counters) const override {
        grid_intersect(grid_, *scene_, rays, hits, counters);
    }

    void occluded(std::span<const Ray> rays, std::span<std::uint8_t> occluded, TraceCounters* counters) const override {
        grid_occluded(grid_, *scene_, rays, occluded, counters);
    }

    MemoryReport memory() const override {
        const std::string cells = std::to_string(grid_.res[0]) + "x" + std::to_string(grid_.res[1]) + "x" +
                                  std::to_string(grid_.res[2]);
        return {{{"cell offsets (" + cells + " cells)", grid_.cell_begin.capacity() * sizeof(std::uint32_t)},
                 {"primitive ids", grid_.prim_ids.capacity() * sizeof(std::uint32_t)},
                 {"leaf blocks", grid_.leaf_blocks.bytes()},
                 {"header", sizeof(UniformGrid)}}};
    }

    CounterSupport counter_support() const override { return {true, true, false, true, true}; }

    /// The cells it was built with (res=0 picks them from the primitive count).
    std::string settings() const override {
        return "cells=" + std::to_string(grid_.res[0]) + "x" + std::to_string(grid_.res[1]) + "x" +
               std::to_string(grid_.res[2]);
    }

private:
    int res_;
    const Scene* scene_ = nullptr;
    UniformGrid grid_;
};

}  // namespace

std::unique_ptr<Accel> make_grid_accel(int res) {
    if (res < 0 || res > kMaxGridRes) throw std::invalid_argument("make_grid_accel: res outside 0..kMaxGridRes");
    return std::make_unique<GridAccel>(res);
}

}  // namespace lsb
