#include "linespace/ntree_traversal.h"

#include <stdexcept>
#include <type_traits>

#include "linespace/ntree_walk.h"

namespace lsb {
namespace {

using namespace ntree_walk;

template <Mode kMode, bool kDense, bool kExpand>
auto walk(const NTreeView& view) {
    return [&view](const PreparedRay& pr, auto& leaves, TraceCounters& counters) {
        Traversal<kMode, kDense, kExpand, std::remove_reference_t<decltype(leaves)>>(view, pr.ray, leaves, counters).run();
    };
}

/// Runs `trace(walk)` with the walk of the view's layout and cell expansion.
template <Mode kMode, class Trace>
void with_layout(const NTreeView& view, Trace&& trace) {
    const bool dense = view.tree->dense, expand = view.expansion != nullptr;
    if (expand) dense ? trace(walk<kMode, true, true>(view)) : trace(walk<kMode, false, true>(view));
    else dense ? trace(walk<kMode, true, false>(view)) : trace(walk<kMode, false, false>(view));
}

/// Runs `trace(walk)` with the walk of the view's line space, layout and cell expansion.
template <class Trace>
void with_walk(const NTreeView& view, Trace&& trace) {
    if (view.table) with_layout<Mode::kTable>(view, trace);
    else if (view.line_spaces) with_layout<Mode::kPaper>(view, trace);
    else with_layout<Mode::kPlain>(view, trace);
}

}  // namespace

void ntree_intersect(const NTreeView& view, std::span<const Ray> rays, std::span<Hit> hits, TraceCounters* counters) {
    if (view.approx_depth > 0) throw std::logic_error("an approximate line space answers any-hit queries only");
    const LeafData leaf = view.tree->leaf_data();
    with_walk(view, [&](auto walk) { trace_closest_hits(*view.scene, leaf, rays, hits, counters, walk); });
}

void ntree_occluded(const NTreeView& view, std::span<const Ray> rays, std::span<std::uint8_t> occluded,
                    TraceCounters* counters) {
    const LeafData leaf = view.tree->leaf_data();
    with_walk(view, [&](auto walk) { trace_any_hits(*view.scene, leaf, rays, occluded, counters, walk); });
}

}  // namespace lsb
