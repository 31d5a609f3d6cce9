#pragma once
/// A dense N-tree (every cell a record) and its counting line space updated in place when
/// primitives move (`linespace:...,count=1`): remove() takes primitives out of the leaves their
/// current geometry was binned into, insert() bins their new geometry into the tree as it is.
/// A cell that becomes empty or non-empty updates its parent's counts and bits. Leaves split
/// and inner nodes merge as a build would decide, freed nodes are reused and the ids compacted,
/// so the tree keeps a rebuild's shape and size (DESIGN.md, "Updating in place"). The result is
/// exact like a build: the same binning, the same shared leaf test.
#include <cstdint>
#include <span>
#include <unordered_map>
#include <vector>

#include "core/scene.h"
#include "linespace/linespace_builder.h"
#include "linespace/mask_atlas.h"
#include "linespace/ntree_node.h"

namespace lsb {

/// What a removal leaves for the insertion after it: the inner nodes it passed through, merged
/// (where a build would make them leaves) once the insertion has put its primitives back.
struct PendingMerges {
    struct Candidate {
        std::uint32_t node, cell, depth;  ///< an inner node's child cell, and the node's depth
    };
    std::vector<Candidate> merge_candidates;
    /// Per inner node whose occupancy changed since the counting line space last followed it,
    /// the occupancy its counts hold: they follow once, by the difference, when the insert
    /// ends, so that a cell emptied by the removal and filled again costs nothing.
    std::unordered_map<std::uint32_t, std::vector<OccupancyWord>> counted_occupancy;
};

struct TreeUpdate {
    NTree& tree;
    const Scene& scene;
    LineSpaces* spaces = nullptr;        ///< with counts and atlas: the counting line space
    LineSpaceCounts* counts = nullptr;
    const MaskAtlas* atlas = nullptr;
    /// Kept from remove_primitives to the next insert_primitives (a move's two halves, between
    /// which the structure is not traced: its counts and bits follow at the insert's end);
    /// null: each removal merges and counts at once.
    PendingMerges* pending = nullptr;
};

/// Takes the primitives out of the tree at the geometry the scene holds now.
void remove_primitives(TreeUpdate& update, std::span<const std::uint32_t> prims);
/// Puts the primitives into the tree at the geometry the scene holds now. Throws InputError
/// when one lies outside the tree's root box (the structure must be built again).
void insert_primitives(TreeUpdate& update, std::span<const std::uint32_t> prims);

}  // namespace lsb
