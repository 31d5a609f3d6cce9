#pragma once
/// Traversal of the N-tree (paper, section 3.1, Algorithm 1) with the optional line-space
/// skip (section 3.4). Top-down, front to back: at every inner node the ray walks the
/// N x N x N child grid with a 3D-DDA (Amanatides & Woo) from the cell of its entry point,
/// with an explicit stack of such walks; empty children are stepped over, inner children are
/// entered, leaves are tested with the shared intersector. Closest hit stops once the best t is
/// at or before the entry of the next cell (everything before it has been tested); any hit
/// stops at the first hit in [tnear, tfar]. A leaf's candidates go through the shared vector
/// pre-test (candidate_filter.h) eight at a time; an 8-entry mailbox skips re-testing a primitive
/// met again in the next leaves (same primitive, same t: the result cannot change).
///
/// Counters: node_visits counts the root and every child cell a walk steps through, empty
/// ones included (as a grid counts its cells); a skip saves the cells it skips. ls_lookups
/// counts line-space lookups, ls_skips those that skipped.
///
/// Line space (sections 3.2 to 3.4, linespace_builder.h): a walk's shaft is the one between
/// the patches holding the entry and exit points of the ray's LINE clipped to the node's box
/// (so a ray that starts or ends inside the node uses the boundary-to-boundary shaft of its
/// extension; points are clamped into their faces: a point on a patch edge, box edge or
/// corner lies in every closed patch containing it). Entry and exit faces are the faces of the
/// entry and exit slab axes. A lookup asks whether a non-empty child lies among the cells the
/// shaft's hull touches AND ahead of the walk's current cell (coordinates >= the current
/// ones where the ray goes up, <= where it goes down): if none does, the rest of the walk is
/// skipped. Lookups are made
///   - when the node is entered and its first cell is empty (the paper's skip of the whole
///     node; a non-empty first cell is touched by the shaft, that lookup could not skip), and
///   - at the first empty cell after the walk has passed a non-empty one (a leaf tested, or
///     an inner child walked or skipped): a ray leaving a surface starts in a non-empty cell,
///     and the rest of its way through the node is often empty.
///
/// Why a skip changes nothing: the cells the rest of the walk would visit are all ahead of
/// the current cell (the DDA moves every coordinate monotonically in the ray's direction), and
/// each lies within the float error e of the exact chord of the line through the node (the
/// DDA's crossings and the entry point are a few ulps off at most). The float entry and exit
/// points are within e of the exact ones, so every such cell is within 3e of the hull of the
/// looked-up shaft, and the atlas marks every cell within kAtlasCellMargin / kAtlasScale of a
/// cell of the hull. So when no marked cell ahead is non-empty, the rest of the walk would
/// only step through empty cells: skipping it loses no hit and tests nothing the walk would
/// have tested. Lookups are made only where the margin exceeds 3e, with e bounded by
/// kPointErrorBound times the ray's scale (|origin| + |root box|, max norm); elsewhere (tiny
/// cells, far origins) the node is walked without them.
#include <cstdint>
#include <span>

#include "harness/core/accel.h"
#include "linespace/linespace_builder.h"
#include "linespace/ntree_node.h"

namespace lsb {

/// What the traversal reads. line_spaces == nullptr: the plain N-tree.
struct NTreeView {
    const NTree* tree = nullptr;
    const Scene* scene = nullptr;
    const LineSpaceTable* line_spaces = nullptr;
};

/// Closest hit per ray (tie rule of ray.h); counters may be null (the timed pass).
void ntree_intersect(const NTreeView& view, std::span<const Ray> rays, std::span<Hit> hits, TraceCounters* counters);
/// Any hit per ray in [tnear, tfar].
void ntree_occluded(const NTreeView& view, std::span<const Ray> rays, std::span<std::uint8_t> occluded,
                    TraceCounters* counters);

}  // namespace lsb
