#pragma once
/// Traversal of the N-tree (paper, section 3.1, Algorithm 1) with the optional line-space
/// skip (section 3.4). Top-down, front to back: at every inner node the ray walks the
/// N x N x N child grid with a 3D-DDA (Amanatides & Woo) from the cell of its entry point,
/// with an explicit stack of such walks; empty children are stepped over, inner children are
/// entered, leaves go to the shared leaf loop (core/leaf_loop.h). Closest hit stops once the
/// best t is at or before the entry of the next cell (everything before it has been tested);
/// any hit stops at the first hit in [tnear, tfar].
///
/// Counters: node_visits counts the root and every child cell a walk steps through, empty
/// ones included (as a grid counts its cells); a skip saves the cells of the skipped node.
/// The walk's parts (HARNESS.md, "Counters"): node_entries counts the walks begun by depth,
/// empty_cells the empty cells stepped, and the skip bound what a perfect skip would save.
///
/// Line-space skip (section 3.4): when an inner node is entered, the shaft between the
/// patches where the ray's line enters and leaves the node is looked up, and an empty shaft
/// skips every child. With the shaft table the same shaft's cells, restricted to the cells
/// ahead of the ray's current cell, are asked again at the first empty cell after a non-empty
/// one, and an empty answer skips the rest of the node (DESIGN.md, "The shaft table"). Why that never loses a hit, and where the lookup is not trusted (far
/// origins, tiny cells): DESIGN.md, "Why a line-space skip never loses a hit".
#include <cstdint>
#include <span>

#include "core/accel.h"
#include "linespace/cell_expansion.h"
#include "linespace/linespace_builder.h"
#include "linespace/ntree_node.h"
#include "linespace/shaft_table.h"

namespace lsb {

/// What the traversal reads. No line spaces and no table: the plain N-tree.
struct NTreeView {
    const NTree* tree = nullptr;
    const Scene* scene = nullptr;
    const LineSpaces* line_spaces = nullptr;  ///< the paper's per-node line spaces
    const ShaftTable* table = nullptr;        ///< or the shared shaft table
    const CellExpansion* expansion = nullptr;  ///< expand=1: empty cells jump across their boxes
    /// > 0 (with line_spaces): any-hit answered approximately: a node at this depth or deeper
    /// that the segment crosses from face to face is decided by its shaft's bit, a crossed
    /// non-empty leaf there blocks; nothing below is tested. Closest hit is not answered.
    int approx_depth = 0;
};

/// Closest hit per ray (tie rule of ray.h); counters may be null (the timed pass).
void ntree_intersect(const NTreeView& view, std::span<const Ray> rays, std::span<Hit> hits, TraceCounters* counters);
/// Any hit per ray in [tnear, tfar].
void ntree_occluded(const NTreeView& view, std::span<const Ray> rays, std::span<std::uint8_t> occluded,
                    TraceCounters* counters);

}  // namespace lsb
