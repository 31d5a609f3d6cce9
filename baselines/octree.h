#pragma once
/// The octree as plain data: a compact node array, the 8 children of an inner node stored
/// consecutively, and the primitive ids of all leaves in one flat array. The builder
/// (octree_builder.cpp) fills it; the parametric traversal (octree_traversal.cpp) reads it.
#include <cstdint>
#include <vector>

#include "core/aabb.h"
#include "core/leaf_blocks.h"

namespace lsb {

/// Depth limit of the builder and of the traversal's stack (the registry's range of `depth`).
inline constexpr int kMaxOctreeDepth = 12;
/// Largest `leaf` the registry accepts.
inline constexpr int kMaxOctreeLeaf = 1024;

/// Child numbering of Revelles et al. (2000): bit 4 = upper half in x, 2 = in y, 1 = in z.
inline constexpr int kChildBit[3] = {4, 2, 1};

/// 8 bytes. Inner: `first` is the index of the first of its 8 children. Leaf: `first` is the
/// offset of its ids in Octree::prim_ids and `count` how many; count 0 marks an empty leaf,
/// which the traversal never enters.
struct OctreeNode {
    static constexpr std::uint32_t kInner = 0xffffffffu;
    std::uint32_t first = 0;
    std::uint32_t count = 0;

    bool is_inner() const { return count == kInner; }
    bool is_empty_leaf() const { return count == 0; }
};
static_assert(sizeof(OctreeNode) == 8);

struct Octree {
    Aabb root;                       ///< a cube enclosing the scene bounds enlarged by the margin
    float margin = 0.0f;             ///< binning_margin(scene bounds): boxes binned this much enlarged
    int depth_limit = 0;             ///< the maximum depth it was built with (root = depth 0)
    std::vector<OctreeNode> nodes;   ///< nodes[0] is the root; empty when the scene has no primitives
    std::vector<std::uint32_t> prim_ids;  ///< the leaves' slots, in blocks of 8 (core/leaf_blocks.h)
    LeafBlocks leaf_blocks;               ///< the rows of those blocks

    bool is_empty() const { return nodes.empty(); }
    LeafData leaf_data() const { return {leaf_blocks.data()}; }
};

/// The box of child `i` of a node box: split at the midpoint, the same float computation in
/// the builder and in the traversal's axis-parallel case.
inline Aabb octree_child_box(const Aabb& box, int i) {
    const Vec3 mid = box.center();
    Aabb child;
    for (int a = 0; a < 3; ++a) {
        const bool upper = (i & kChildBit[a]) != 0;
        child.lo[a] = upper ? mid[a] : box.lo[a];
        child.hi[a] = upper ? box.hi[a] : mid[a];
    }
    return child;
}

}  // namespace lsb
