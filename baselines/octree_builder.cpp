#include "baselines/octree_builder.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <stdexcept>
#include <atomic>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/budget.h"
#include "core/error.h"
#include "core/overlap.h"

namespace lsb {
namespace {

/// A node of the pointer tree the builder grows before flattening (pbrt's habit).
struct BuildNode {
    std::vector<std::uint32_t> prims;      // leaf only
    std::unique_ptr<BuildNode[]> children;  // 8, inner only
};

/// Lists this long are split into children in parallel; shorter ones serially.
constexpr std::size_t kParallelPrims = 4096;

bool contains_box(const Aabb& outer, const Aabb& inner) { return outer.contains(inner.lo) && outer.contains(inner.hi); }

class OctreeBuilder {
public:
    OctreeBuilder(const Scene& scene, const OctreeConfig& config, std::uint64_t budget)
        : scene_(scene), config_(config), budget_(budget), margin_(binning_margin(scene.bounds)) {
        bounds_.resize(scene.prim_count());
        tbb::parallel_for(std::uint32_t(0), scene.prim_count(), [&](std::uint32_t p) { bounds_[p] = scene.prim_bounds(p); });
    }

    float margin() const { return margin_; }

    /// Every primitive that can be hit (degenerate triangles never are), ascending.
    std::vector<std::uint32_t> root_prims() const {
        std::vector<std::uint32_t> prims;
        prims.reserve(scene_.prim_count());
        for (std::uint32_t p = 0; p < scene_.prim_count(); ++p)
            if (scene_.is_sphere(p) || !scene_.degenerate[p]) prims.push_back(p);
        return prims;
    }

    /// Top-down: a node becomes a leaf when it holds at most leaf_size primitives, is at the
    /// maximum depth or its children would be narrower than twice the margin; otherwise its
    /// primitives go to every child they overlap.
    void build(BuildNode& node, const Aabb& box, int depth, std::vector<std::uint32_t> prims) {
        // Children narrower than twice the margin would each hold what their parent holds
        // (DESIGN.md, "Binning margin"): a scene small against its coordinates stops here.
        const bool too_narrow = 0.5f * min_component(box.extent()) < 2.0f * margin_;
        if (prims.size() <= std::size_t(config_.leaf_size) || depth >= config_.depth || too_narrow) {
            charge(0, prims.size());
            node.prims = std::move(prims);
            return;
        }
        charge(8, 0);
        std::vector<std::uint32_t> lists[8];
        distribute(box, prims, lists);
        const bool parallel = prims.size() >= kParallelPrims;
        std::vector<std::uint32_t>().swap(prims);  // the children hold them now
        node.children = std::make_unique<BuildNode[]>(8);
        auto build_child = [&](int i) { build(node.children[i], octree_child_box(box, i), depth + 1, std::move(lists[i])); };
        if (parallel) tbb::parallel_for(0, 8, build_child);
        else
            for (int i = 0; i < 8; ++i) build_child(i);
    }

private:
    /// Which children a primitive overlaps (exact test on the child boxes enlarged by the
    /// margin), as a bit mask; children its bounds cannot reach are not tested.
    std::uint8_t child_mask(std::uint32_t p, const Aabb (&boxes)[8], Vec3 mid) const {
        const Aabb& b = bounds_[p];
        int lower = 0, upper = 0;  // per axis: may overlap the lower / the upper half
        for (int a = 0; a < 3; ++a) {
            if (b.lo[a] <= mid[a] + 2.0f * margin_) lower |= kChildBit[a];
            if (b.hi[a] >= mid[a] - 2.0f * margin_) upper |= kChildBit[a];
        }
        std::uint8_t mask = 0;
        std::optional<TriangleBoxTester> tester;  // set up once, at the first box that needs it
        for (int i = 0; i < 8; ++i) {
            if ((i & ~upper) != 0 || (~i & 7 & ~lower) != 0) continue;  // a half the bounds miss
            bool overlaps = contains_box(boxes[i], b);
            if (!overlaps && scene_.is_sphere(p)) overlaps = sphere_overlaps_box(scene_.sphere(p), boxes[i]);
            else if (!overlaps) {
                if (!tester) tester.emplace(scene_.triangles[p]);
                overlaps = tester->overlaps(boxes[i]);
            }
            if (overlaps) mask |= std::uint8_t(1u << i);
        }
        return mask;
    }

    /// Child lists in the order of the parent's (so leaves stay sorted): masks in parallel,
    /// then one serial pass.
    void distribute(const Aabb& box, const std::vector<std::uint32_t>& prims, std::vector<std::uint32_t> (&lists)[8]) const {
        Aabb boxes[8];
        for (int i = 0; i < 8; ++i) boxes[i] = enlarged(octree_child_box(box, i), margin_);
        const Vec3 mid = box.center();
        std::vector<std::uint8_t> masks(prims.size());
        auto compute = [&](std::size_t k) { masks[k] = child_mask(prims[k], boxes, mid); };
        if (prims.size() >= kParallelPrims)
            tbb::parallel_for(tbb::blocked_range<std::size_t>(0, prims.size(), 1024), [&](const auto& r) {
                for (std::size_t k = r.begin(); k != r.end(); ++k) compute(k);
            });
        else
            for (std::size_t k = 0; k < prims.size(); ++k) compute(k);
        for (std::size_t k = 0; k < prims.size(); ++k)
            for (int i = 0; i < 8; ++i)
                if (masks[k] & (1u << i)) lists[i].push_back(prims[k]);
    }

    /// Running size of the flattened tree, checked against the budget while it grows.
    void charge(std::uint64_t nodes, std::uint64_t refs) {
        // A reference costs its id and its share of the leaf block (core/leaf_blocks.h).
        const std::uint64_t bytes = nodes * sizeof(OctreeNode) + refs * (sizeof(std::uint32_t) + sizeof(PrimBlock) / kBlockLanes);
        const std::uint64_t total = bytes_.fetch_add(bytes, std::memory_order_relaxed) + bytes;
        const std::uint64_t all_refs = refs_.fetch_add(refs, std::memory_order_relaxed) + refs;
        const std::string name = "octree:depth=" + std::to_string(config_.depth) + ",leaf=" + std::to_string(config_.leaf_size);
        if (budget_ != 0 && total > budget_)
            throw over_budget(name, total, "nodes and primitive ids built so far", budget_);
        if (all_refs > std::numeric_limits<std::uint32_t>::max())
            throw InputError(name + ": more than 2^32 - 1 primitive references");
    }

    const Scene& scene_;
    OctreeConfig config_;
    std::uint64_t budget_;
    float margin_;
    std::vector<Aabb> bounds_;
    std::atomic<std::uint64_t> bytes_{sizeof(OctreeNode)};  // the root
    std::atomic<std::uint64_t> refs_{0};
};

void count_nodes(const BuildNode& node, std::size_t& nodes, std::size_t& refs) {
    if (!node.children) {
        refs += node.prims.size();
        return;
    }
    nodes += 8;
    for (int i = 0; i < 8; ++i) count_nodes(node.children[i], nodes, refs);
}

/// Depth first, each node's 8 children consecutive.
void flatten(const BuildNode& node, std::uint32_t index, Octree& tree) {
    if (!node.children) {
        const std::uint64_t first = append_leaf(tree.prim_ids, node.prims.data(), node.prims.data() + node.prims.size());
        tree.nodes[index] = {std::uint32_t(first), std::uint32_t(node.prims.size())};
        return;
    }
    const auto first = std::uint32_t(tree.nodes.size());
    tree.nodes[index] = {first, OctreeNode::kInner};
    tree.nodes.resize(first + 8);
    for (int i = 0; i < 8; ++i) flatten(node.children[i], first + std::uint32_t(i), tree);
}

/// A cube anchored at the low corner of the enlarged bounds: cubic cells like the classic
/// octree, and a flat scene lies at the cube's low face instead of on a midplane, where the
/// margin would copy every primitive into both halves at every level.
Aabb root_cube(const Aabb& padded) {
    const float side = max_component(padded.extent());
    Aabb cube{padded.lo, padded.lo + Vec3(side)};
    cube.hi = max(cube.hi, padded.hi);  // the sum may round below padded.hi
    return cube;
}

}  // namespace

Octree build_octree(const Scene& scene, const OctreeConfig& config, const BuildOptions& options) {
    if (config.depth < 1 || config.depth > kMaxOctreeDepth || config.leaf_size < 1)
        throw std::invalid_argument("build_octree: depth or leaf outside the registry's ranges");
    Octree tree;
    tree.depth_limit = config.depth;
    if (scene.bounds.is_empty()) return tree;  // no primitives: no nodes, every ray misses

    BuildNode root;
    tbb::task_arena arena(options.threads > 0 ? options.threads : tbb::task_arena::automatic);
    arena.execute([&] {
        OctreeBuilder builder(scene, config, options.memory_budget_bytes);
        tree.margin = builder.margin();
        tree.root = root_cube(enlarged(scene.bounds, tree.margin));
        builder.build(root, tree.root, 0, builder.root_prims());
    });

    std::size_t nodes = 1, refs = 0;
    count_nodes(root, nodes, refs);
    tree.nodes.reserve(nodes);
    tree.prim_ids.reserve(refs);
    tree.nodes.resize(1);
    flatten(root, 0, tree);
    pad_to_blocks(tree.prim_ids);
    tree.prim_ids.shrink_to_fit();
    arena.execute([&] { tree.leaf_blocks = LeafBlocks(scene, tree.prim_ids); });
    return tree;
}

}  // namespace lsb
