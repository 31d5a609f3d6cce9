#pragma once
/// The flattened N-tree (paper, section 3.1): plain data, written by ntree_builder and read
/// by ntree_traversal. Every inner node has N x N x N equal children; only leaves hold
/// primitive ids; an empty child is never entered. The root, when the tree is not empty, is
/// inner node 0 (it is always subdivided), and inner nodes are numbered level by level.
/// By default only non-empty children have a slot, so a sparse node costs its occupancy bits,
/// not N^3 slots; a dense tree (the paper's layout) gives every cell a slot.
#include <bit>
#include <cstdint>
#include <vector>

#include "core/aabb.h"
#include "core/leaf_blocks.h"

namespace lsb {

inline constexpr int kNTreeMinN = 2, kNTreeMaxN = 16;
inline constexpr int kNTreeMinDepth = 1, kNTreeMaxDepth = 8;

/// A child of an inner node: a leaf (count > 0 slots from prim_ids[first], laid out in blocks:
/// core/leaf_blocks.h), an empty cell (count == 0, only in a dense tree)
/// or an inner node (count == kInnerChild, first = its node index). Empty children have no
/// slot: a node's slots are stored densely in cell order, found through its occupancy bits.
struct NTreeChild {
    std::uint32_t first = 0;
    std::uint32_t count = 0;
};
inline constexpr std::uint32_t kInnerChild = 0xffffffffu;

/// 64 child cells of a node: one bit per non-empty child, and how many of the node's
/// children before these 64 are non-empty (the rank of the first slot of this word).
struct OccupancyWord {
    std::uint64_t bits = 0;
    std::uint32_t rank = 0;
};

/// An inner node with the box data the traversal needs precomputed.
struct NTreeNode {
    Vec3 lo, hi;                    ///< the node's box
    Vec3 cell;                      ///< extent of one child cell, (hi - lo) / N
    Vec3 inv_cell;                  ///< N / (hi - lo)
    std::uint32_t first_child = 0;  ///< slot of its first non-empty child in NTree::children
    std::uint32_t depth = 0;        ///< 0 for the root
};

/// An inner node over `box` at `depth`, its first child slot still to be set.
inline NTreeNode make_ntree_node(const Aabb& box, int n, std::uint32_t depth) {
    NTreeNode node;
    node.lo = box.lo;
    node.hi = box.hi;
    const Vec3 ext = box.hi - box.lo;
    node.cell = ext / float(n);
    node.inv_cell = Vec3(float(n) / ext.x, float(n) / ext.y, float(n) / ext.z);
    node.depth = depth;
    return node;
}

/// Child cell (x, y, z) of a node, x fastest: the order of occupancy bits, child slots and
/// atlas masks.
constexpr std::uint32_t cell_index(int n, int x, int y, int z) {
    return std::uint32_t(x) + std::uint32_t(n) * (std::uint32_t(y) + std::uint32_t(n) * std::uint32_t(z));
}

/// Coordinate of the k-th of n equal splits of [lo, hi]; exact at both ends, and the same
/// float for a cell's upper bound and its neighbour's lower bound, so children tile the node.
inline float split_coordinate(float lo, float hi, int k, int n) {
    if (k <= 0) return lo;
    if (k >= n) return hi;
    return lo + (hi - lo) * (float(k) / float(n));
}

inline Aabb child_box(const NTreeNode& node, int n, int x, int y, int z) {
    const int c[3] = {x, y, z};
    Aabb b;
    for (int a = 0; a < 3; ++a) {
        b.lo[a] = split_coordinate(node.lo[a], node.hi[a], c[a], n);
        b.hi[a] = split_coordinate(node.lo[a], node.hi[a], c[a] + 1, n);
    }
    return b;
}

struct NTree {
    int n = 0;                                ///< children per axis
    bool dense = false;                       ///< every inner node has all N^3 child records
    int max_depth = 0;                        ///< d: leaves are at depth <= d
    std::uint32_t max_leaf_prims = 0;         ///< the split threshold it was built with
    Aabb root_box;                            ///< padded scene bounds (empty for an empty tree)
    float root_max_abs = 0;                   ///< largest |coordinate| of the root box
    float margin = 0;                         ///< binning margin the tree was built with
    std::vector<NTreeNode> nodes;             ///< inner nodes, root first
    std::vector<OccupancyWord> occupancy;     ///< occupancy_words per inner node
    std::uint32_t occupancy_words = 0;        ///< ceil(N^3 / 64)
    std::vector<NTreeChild> children;         ///< the non-empty children of every inner node
    std::vector<std::uint32_t> prim_ids;      ///< the leaves' primitive ids, in blocks of 8 slots
    LeafBlocks leaf_blocks;                   ///< the rows of those blocks

    bool empty() const { return nodes.empty(); }
    std::uint32_t cells_per_node() const { return std::uint32_t(n) * std::uint32_t(n) * std::uint32_t(n); }
    const OccupancyWord* occupancy_of(std::uint32_t node) const {
        return occupancy.data() + std::size_t(node) * occupancy_words;
    }
    static bool is_occupied(const OccupancyWord* occ, std::uint32_t cell) {
        return (occ[cell >> 6].bits >> (cell & 63u)) & 1u;
    }
    /// Non-empty children before `cell` in its node.
    static std::uint32_t rank_of(const OccupancyWord* occ, std::uint32_t cell) {
        const OccupancyWord& w = occ[cell >> 6];
        const std::uint64_t below = (std::uint64_t(1) << (cell & 63u)) - 1;
        return w.rank + std::uint32_t(std::popcount(w.bits & below));
    }
    /// Slot of an occupied child cell: the node's first slot plus the cell's rank (a dense
    /// tree: plus the cell).
    std::uint32_t slot_of(const NTreeNode& node, const OccupancyWord* occ, std::uint32_t cell) const {
        return node.first_child + (dense ? cell : rank_of(occ, cell));
    }
    /// Bytes of the node records, occupancy words and child slots.
    std::uint64_t node_bytes() const {
        return nodes.capacity() * sizeof(NTreeNode) + occupancy.capacity() * sizeof(OccupancyWord) +
               children.capacity() * sizeof(NTreeChild);
    }
    std::uint64_t prim_id_bytes() const { return prim_ids.capacity() * sizeof(std::uint32_t); }
    LeafData leaf_data() const { return {leaf_blocks.data()}; }
    /// Everything the tree holds: nodes, ids and leaf blocks.
    std::uint64_t bytes() const { return node_bytes() + prim_id_bytes() + leaf_blocks.bytes(); }
};

}  // namespace lsb
