#pragma once
/// Traversal of the N-tree (paper, section 3.1, Algorithm 1) with the optional line-space
/// skip (section 3.4). Top-down, front to back: at every inner node the ray walks the
/// N x N x N child grid with a 3D-DDA (Amanatides & Woo) from the cell of its entry point,
/// with an explicit stack of such walks; empty children are stepped over, inner children are
/// entered, leaves are tested with the shared intersector. Closest hit stops once the best t is
/// at or before the entry of the next cell (everything before it has been tested); any hit
/// stops at the first hit in [tnear, tfar]. An 8-entry mailbox skips re-testing a primitive
/// met again in the next leaves (same primitive, same t: the result cannot change).
///
/// Counters: node_visits counts the root and every child cell a walk steps through, empty
/// ones included (as a grid counts its cells); a skip saves the cells of the skipped node.
///
/// Line-space skip: when an inner node is entered, the ray's LINE is clipped to the node's
/// box (so a ray that starts or ends inside the node looks up the boundary-to-boundary shaft
/// of its extension, a superset of its segment), its entry and exit points are mapped to the
/// patches of the slab faces they lie on (clamped into the face: a point on a patch edge, box
/// edge or corner lies in every closed patch that contains it, and any one of them gives a
/// shaft whose hull holds the segment), and an empty shaft skips all children. Entry and exit
/// faces are the faces of the entry and exit slab axes, so they always differ. No lookup is
/// made when the walk's first cell is non-empty: the shaft touches that cell, it cannot skip.
///
/// Why a skip never loses a hit: a primitive hit at t in the node's interval has a point q of
/// the exact ray within float error e of it; q lies in (or within e of) some child C, and C
/// holds the primitive because binning enlarges cells by binning_margin > 2e. The float entry
/// and exit points are within e of the exact ones, so q is within 3e of the looked-up shaft's
/// hull, and the atlas marks every cell within kAtlasCellMargin / kAtlasScale of a cell of the
/// hull. The lookup is made only where that margin exceeds 3e, with e bounded by
/// kPointErrorBound times the ray's scale (|origin| + |root box|, max norm); elsewhere (tiny
/// cells, far origins) the node is traversed without the skip.
#include <cstdint>
#include <span>

#include "core/accel.h"
#include "linespace/linespace_builder.h"
#include "linespace/ntree_node.h"

namespace lsb {

/// What the traversal reads. line_spaces == nullptr: the plain N-tree.
struct NTreeView {
    const NTree* tree = nullptr;
    const Scene* scene = nullptr;
    const LineSpaces* line_spaces = nullptr;
};

/// Closest hit per ray (tie rule of ray.h); counters may be null (the timed pass).
void ntree_intersect(const NTreeView& view, std::span<const Ray> rays, std::span<Hit> hits, TraceCounters* counters);
/// Any hit per ray in [tnear, tfar].
void ntree_occluded(const NTreeView& view, std::span<const Ray> rays, std::span<std::uint8_t> occluded,
                    TraceCounters* counters);

}  // namespace lsb
