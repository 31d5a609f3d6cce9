// `octree[:depth=D,leaf=L]`: the Accel wrapper around Octree, its builder and its traversal.
#include "baselines/octree_accel.h"

#include <stdexcept>
#include <string>

#include "baselines/octree.h"
#include "baselines/octree_builder.h"
#include "baselines/octree_traversal.h"
#include "core/error.h"

namespace lsb {
namespace {

class OctreeAccel final : public Accel {
public:
    explicit OctreeAccel(const OctreeConfig& config) : config_(config) {}

    std::string spec() const override {
        return "octree:depth=" + std::to_string(config_.depth) + ",leaf=" + std::to_string(config_.leaf_size);
    }

    void build(const Scene& scene, const BuildOptions& options) override {
        scene_ = &scene;
        tree_ = build_octree(scene, config_, options);
    }

    void intersect(std::span<const Ray> rays, std::span<Hit> hits, TraceCounters* counters) const override {
        octree_intersect(tree_, *scene_, rays, hits, counters);
    }

    void occluded(std::span<const Ray> rays, std::span<std::uint8_t> occluded, TraceCounters* counters) const override {
        octree_occluded(tree_, *scene_, rays, occluded, counters);
    }

    MemoryReport memory() const override {
        return {{{"nodes", tree_.nodes.capacity() * sizeof(OctreeNode)},
                 {"primitive ids", tree_.prim_ids.capacity() * sizeof(std::uint32_t)},
                 {"leaf blocks", tree_.leaf_blocks.bytes()},
                 {"header", sizeof(Octree)}}};
    }

    CounterSupport counter_support() const override { return {true, true, false, true, false}; }

private:
    OctreeConfig config_;
    const Scene* scene_ = nullptr;
    Octree tree_;
};

}  // namespace

std::unique_ptr<Accel> make_octree_accel(int depth, int leaf_size) {
    if (depth < 1 || depth > kMaxOctreeDepth || leaf_size < 1 || leaf_size > kMaxOctreeLeaf)
        throw std::invalid_argument("make_octree_accel: depth or leaf outside the registry's ranges");
    return std::make_unique<OctreeAccel>(OctreeConfig{depth, leaf_size});
}

}  // namespace lsb
