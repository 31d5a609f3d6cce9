#include "linespace/ntree_builder.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <span>

#include "harness/core/error.h"
#include "harness/core/overlap.h"

namespace lsb {
namespace {

/// Primitives per parallel binning task of one node.
constexpr std::size_t kBinChunk = 4096;

/// A node of the level being built, with the primitives binned into it.
struct PendingNode {
    std::uint32_t node = 0;
    std::vector<std::uint32_t> prims;
};

/// The primitives of every child of one node, as ranges of one array (cell order).
struct ChildBins {
    std::vector<std::uint32_t> offsets;  ///< N^3 + 1
    std::vector<std::uint32_t> prims;
};

NTreeNode make_node(const Aabb& box, int n, std::uint32_t depth) {
    NTreeNode node;
    node.lo = box.lo;
    node.hi = box.hi;
    const Vec3 ext = box.hi - box.lo;
    node.cell = ext / float(n);
    node.inv_cell = Vec3(float(n) / ext.x, float(n) / ext.y, float(n) / ext.z);
    node.depth = depth;
    return node;
}

bool prim_overlaps_box(const Scene& scene, std::uint32_t prim, const Aabb& box) {
    if (prim < scene.triangle_count()) return triangle_overlaps_box(scene.triangles[prim], box);
    return sphere_overlaps_box(scene.sphere(prim), box);
}

/// Child index range along `axis` that can overlap [lo, hi] enlarged by the margin; one more
/// margin of slack absorbs the rounding of the index computation (the exact test decides).
void candidate_range(const NTreeNode& node, int n, int axis, float lo, float hi, float margin, int& i0, int& i1) {
    auto index = [&](float x) {
        const float f = (x - node.lo[axis]) * node.inv_cell[axis];
        return int(std::clamp(f, 0.0f, float(n - 1)));
    };
    i0 = index(lo - 2.0f * margin);
    i1 = index(hi + 2.0f * margin);
}

/// Bins a node's primitives into its N^3 children with the exact overlap tests; stable
/// (each child keeps the node's primitive order), parallel over chunks of primitives.
ChildBins bin_into_children(const Scene& scene, const NTreeNode& node, int n, float margin,
                            std::span<const std::uint32_t> prims) {
    struct CellPrim {
        std::uint32_t cell, prim;
    };
    const std::size_t chunks = (prims.size() + kBinChunk - 1) / kBinChunk;
    std::vector<std::vector<CellPrim>> pairs(chunks);
    tbb::parallel_for(std::size_t(0), chunks, [&](std::size_t c) {
        const std::size_t end = std::min(prims.size(), (c + 1) * kBinChunk);
        for (std::size_t i = c * kBinChunk; i < end; ++i) {
            const std::uint32_t prim = prims[i];
            const Aabb b = scene.prim_bounds(prim);
            int lo[3], hi[3];
            for (int a = 0; a < 3; ++a) candidate_range(node, n, a, b.lo[a], b.hi[a], margin, lo[a], hi[a]);
            for (int z = lo[2]; z <= hi[2]; ++z)
                for (int y = lo[1]; y <= hi[1]; ++y)
                    for (int x = lo[0]; x <= hi[0]; ++x)
                        if (prim_overlaps_box(scene, prim, enlarged(child_box(node, n, x, y, z), margin)))
                            pairs[c].push_back({cell_index(n, x, y, z), prim});
        }
    });
    ChildBins bins;
    const std::uint32_t cells = std::uint32_t(n) * n * n;
    bins.offsets.assign(cells + 1, 0);
    for (const auto& chunk : pairs)
        for (const CellPrim& cp : chunk) ++bins.offsets[cp.cell + 1];
    for (std::uint32_t c = 0; c < cells; ++c) bins.offsets[c + 1] += bins.offsets[c];
    bins.prims.resize(bins.offsets[cells]);
    std::vector<std::uint32_t> cursor(bins.offsets.begin(), bins.offsets.end() - 1);
    for (const auto& chunk : pairs)
        for (const CellPrim& cp : chunk) bins.prims[cursor[cp.cell]++] = cp.prim;
    return bins;
}

/// What the structure will hold at least, given the tree so far and the pending references;
/// refuses the build, with that estimate by part, once it is over the budget.
struct BudgetLedger {
    const NTreeBuildConfig& config;
    std::uint64_t per_inner;

    std::uint64_t at_least(std::uint64_t inner_nodes, std::uint64_t slots, std::uint64_t prim_refs) const {
        return config.reserved_bytes + inner_nodes * per_inner + slots * sizeof(NTreeChild) +
               prim_refs * sizeof(std::uint32_t);
    }
    bool over(std::uint64_t bytes) const { return config.memory_budget_bytes != 0 && bytes > config.memory_budget_bytes; }

    void check(std::uint64_t inner_nodes, std::uint64_t slots, std::uint64_t prim_refs) const {
        const std::uint64_t needed = at_least(inner_nodes, slots, prim_refs);
        if (!over(needed)) return;
        auto mb = [](std::uint64_t b) { return std::to_string((b + (1u << 20) - 1) >> 20) + " MB"; };
        const char* nodes = config.extra_bytes_per_inner ? " inner nodes with line spaces " : " inner nodes ";
        std::string parts = std::to_string(inner_nodes) + nodes + mb(inner_nodes * per_inner) + ", " +
                            std::to_string(slots) + " child slots " + mb(slots * sizeof(NTreeChild)) + ", " +
                            std::to_string(prim_refs) + " primitive ids " + mb(prim_refs * sizeof(std::uint32_t));
        if (config.reserved_bytes) parts = config.reserved_what + " " + mb(config.reserved_bytes) + ", " + parts;
        throw InputError("structure '" + config.spec + "' needs at least " + std::to_string(needed) + " bytes (" +
                         mb(needed) + ": " + parts + ") but the memory budget is " +
                         std::to_string(config.memory_budget_bytes) + " bytes (" + mb(config.memory_budget_bytes) + ")");
    }
};

}  // namespace

std::uint64_t ntree_inner_node_bytes(int n) {
    const std::uint64_t cells = std::uint64_t(n) * n * n;
    return sizeof(NTreeNode) + (cells + 63) / 64 * sizeof(OccupancyWord);
}

Aabb ntree_root_box(const Aabb& bounds) {
    const float margin = binning_margin(bounds);
    const Vec3 ext = bounds.extent();
    const float floor = std::max(max_component(ext) / 16.0f, 8.0f * margin);
    Aabb box = bounds;
    for (int a = 0; a < 3; ++a) {
        if (ext[a] >= floor) continue;
        const float c = 0.5f * (bounds.lo[a] + bounds.hi[a]);
        box.lo[a] = std::min(bounds.lo[a], c - 0.5f * floor);
        box.hi[a] = std::max(bounds.hi[a], c + 0.5f * floor);
    }
    return enlarged(box, margin);
}

NTree build_ntree(const Scene& scene, const NTreeBuildConfig& config) {
    const int n = config.n;
    NTree tree;
    tree.n = n;
    tree.max_depth = config.max_depth;
    tree.occupancy_words = (tree.cells_per_node() + 63) / 64;
    const BudgetLedger ledger{config, ntree_inner_node_bytes(n) + config.extra_bytes_per_inner};

    PendingNode root;
    for (std::uint32_t p = 0; p < scene.prim_count(); ++p)
        if (p >= scene.triangle_count() || !scene.degenerate[p]) root.prims.push_back(p);  // never hit otherwise
    // Even an empty tree is refused when the rest of the structure alone is over the budget.
    ledger.check(root.prims.empty() ? 0 : 1, 0, root.prims.size());
    if (root.prims.empty()) return tree;

    const float margin = binning_margin(scene.bounds);
    tree.root_box = ntree_root_box(scene.bounds);
    tree.root_max_abs = max_component(max(abs(tree.root_box.lo), abs(tree.root_box.hi)));
    tree.nodes.push_back(make_node(tree.root_box, n, 0));
    std::vector<PendingNode> level;
    level.push_back(std::move(root));
    const std::uint32_t cells = tree.cells_per_node();

    while (!level.empty()) {
        tree.occupancy.resize(tree.nodes.size() * std::size_t(tree.occupancy_words));
        std::uint64_t pending_refs = 0;
        for (const PendingNode& p : level) pending_refs += p.prims.size();
        const std::uint64_t refs_so_far = tree.prim_ids.size() + pending_refs;
        const std::uint64_t committed = ledger.at_least(tree.nodes.size(), tree.children.size(), refs_so_far);

        // Bin every node of the level; stop early once the references alone exceed the budget.
        std::vector<ChildBins> bins(level.size());
        std::atomic<std::uint64_t> binned_refs{0};
        std::atomic<bool> over{false};
        tbb::parallel_for(std::size_t(0), level.size(), [&](std::size_t i) {
            if (over.load(std::memory_order_relaxed)) return;
            bins[i] = bin_into_children(scene, tree.nodes[level[i].node], n, margin, level[i].prims);
            const std::uint64_t refs = binned_refs += bins[i].prims.size();
            if (ledger.over(committed + refs * sizeof(std::uint32_t))) over = true;
        });
        if (over) ledger.check(tree.nodes.size(), tree.children.size(), refs_so_far + binned_refs);

        // Flatten: each node's non-empty children get consecutive slots in cell order; leaves
        // append their ids, subdivided children become nodes of the next level.
        std::vector<PendingNode> next;
        for (std::size_t i = 0; i < level.size(); ++i) {
            const std::uint32_t parent = level[i].node;
            level[i].prims = {};
            const NTreeNode node = tree.nodes[parent];  // a copy: nodes grows below
            tree.nodes[parent].first_child = std::uint32_t(tree.children.size());
            OccupancyWord* occ = tree.occupancy.data() + std::size_t(parent) * tree.occupancy_words;
            std::uint32_t rank = 0;
            for (std::uint32_t c = 0; c < cells; ++c) {
                if ((c & 63u) == 0) occ[c >> 6].rank = rank;
                const std::uint32_t begin = bins[i].offsets[c], count = bins[i].offsets[c + 1] - begin;
                if (count == 0) continue;
                occ[c >> 6].bits |= std::uint64_t(1) << (c & 63u);
                ++rank;
                const Aabb box = child_box(node, n, int(c % n), int(c / n % n), int(c / (n * n)));
                const bool split = int(node.depth) + 1 < config.max_depth && count > config.max_leaf_prims &&
                                   min_component(box.extent()) / float(n) >= 2.0f * margin;
                const auto ids = bins[i].prims.begin() + begin;
                if (split) {
                    tree.children.push_back({std::uint32_t(tree.nodes.size()), kInnerChild});
                    tree.nodes.push_back(make_node(box, n, node.depth + 1));
                    next.push_back({tree.children.back().first, {ids, ids + count}});
                } else {
                    tree.children.push_back({std::uint32_t(tree.prim_ids.size()), count});
                    tree.prim_ids.insert(tree.prim_ids.end(), ids, ids + count);
                }
            }
            if (tree.children.size() > 0xffffffffull || tree.prim_ids.size() > 0xffffffffull)
                throw InputError("structure '" + config.spec + "': more slots than 32-bit indices address");
            bins[i] = {};
        }
        level = std::move(next);
        std::uint64_t refs = tree.prim_ids.size();
        for (const PendingNode& p : level) refs += p.prims.size();
        ledger.check(tree.nodes.size(), tree.children.size(), refs);
    }
    tree.nodes.shrink_to_fit();
    tree.children.shrink_to_fit();
    tree.occupancy.shrink_to_fit();
    tree.prim_ids.shrink_to_fit();
    return tree;
}

}  // namespace lsb
