#pragma once
/// The packet walk down the N-tree (ntree_packet.h; DESIGN.md, "Packet traversal"): a packet's
/// rays step together through the slices of every inner node they enter, the union of their
/// footprints visited once, each non-empty cell handed to the rays whose footprint holds it.
/// A part of ntree_packet.cpp, in an unnamed namespace as it was there (ntree_packet_lanes.h
/// says why).
#include <bit>
#include <cstdint>

#include "core/leaf_loop.h"
#include "linespace/ntree_packet_lanes.h"
#include "linespace/ntree_packet_lookup.h"
#include "linespace/ntree_walk.h"

namespace lsb::ntree_packet {
namespace {

/// The lanes of `mask` whose segment meets the box enlarged by `eps` (a quarter of the
/// binning margin) and, given `best`, enters it before the ray's best t, with their t range in
/// it. The enlargement is far above the rounding of the slab test and keeps the test
/// conservative: a ray that passes through the exact box always passes (DESIGN.md).
[[gnu::always_inline]] inline Mask clip_lanes(const PacketRays& rays, const Vec3& lo, const Vec3& hi, float eps,
                                              const float* best, Mask mask, VF& t_in, VF& t_out) {
    VF tn = load(rays.tnear), tf = load(rays.tfar);
    VI inside = VI{} - 1;
    for (int a = 0; a < 3; ++a) {
        const float lo_a = lo[a] - eps, hi_a = hi[a] + eps;
        const VF o = load(rays.org[a]), inv = load(rays.inv[a]);
        const VI parallel = load(rays.parallel[a]);
        const VF t_lo = (lo_a - o) * inv, t_hi = (hi_a - o) * inv;
        tn = parallel ? tn : vmax(tn, vmin(t_lo, t_hi));
        tf = parallel ? tf : vmin(tf, vmax(t_lo, t_hi));
        inside &= ~parallel | ((o >= lo_a) & (o <= hi_a));
    }
    VI ok = inside & (tn <= tf);
    if (best) ok &= tn < load(best);
    t_in = tn;
    t_out = tf;
    return mask & lanes_of(ok);
}

/// Bit i: cell first + i * stride of the node is occupied, for i < count (count <= 16).
std::uint32_t occupied_run(const OccupancyWord* occ, std::uint32_t first, int stride, int count) {
    if (stride == 1) {  // one or two occupancy words
        const std::uint32_t word = first >> 6, shift = first & 63u;
        std::uint64_t bits = occ[word].bits >> shift;
        if (shift + std::uint32_t(count) > 64u) bits |= occ[word + 1].bits << (64u - shift);
        return std::uint32_t(bits) & ((std::uint32_t(1) << count) - 1u);
    }
    std::uint32_t run = 0;
    for (int i = 0; i < count; ++i) run |= std::uint32_t(NTree::is_occupied(occ, first + std::uint32_t(i * stride))) << i;
    return run;
}

/// The cells of a node's face grid across the major axis (b = (major + 1) % 3, then c) that
/// rays' entry points span: add() widens it by the lanes of `mask` at their t0.
struct FaceSpan {
    int u0, u1, v0, v1;
    explicit FaceSpan(int n) : u0(n), u1(-1), v0(n), v1(-1) {}
    void add(const PacketRays& p, const NTreeNode& node, int n, Mask mask, VF t0) {
        const int b = (p.major + 1) % 3, c = 3 - p.major - b;
        const VI on = vector_of(mask);
        const VI u = slices_of(load(p.org[b]), load(p.dir[b]), t0, node.lo[b], node.inv_cell[b], n);
        const VI v = slices_of(load(p.org[c]), load(p.dir[c]), t0, node.lo[c], node.inv_cell[c], n);
        u0 = std::min(u0, hmin(on ? u : VI{} + n)), u1 = std::max(u1, hmax(on ? u : VI{} - 1));
        v0 = std::min(v0, hmin(on ? v : VI{} + n)), v1 = std::max(v1, hmax(on ? v : VI{} - 1));
    }
    int cells() const { return (u1 - u0 + 1) * (v1 - v0 + 1); }
};

/// The box of child `cell` of a node as the walks test it: lo + c * cell is within a few ulps
/// of the exact box (child_box), far inside the quarter margin their slab tests add.
void cell_box(const NTreeNode& node, const int* cell, Vec3& lo, Vec3& hi) {
    for (int a = 0; a < 3; ++a) lo[a] = node.lo[a] + float(cell[a]) * node.cell[a], hi[a] = lo[a] + node.cell[a];
}

/// One packet's walk down the tree; leaves[l] (core/leaf_loop.h) tests the leaves of ray l.
template <bool kLineSpace, bool kDense, class Leaves>
class PacketWalk {
public:
    static constexpr bool kCount = Leaves::kCounting;
    /// The single-ray walk a ray takes alone below a node where the packet spreads.
    using Alone = ntree_walk::Traversal<kLineSpace ? ntree_walk::Mode::kPaper : ntree_walk::Mode::kPlain, kDense, false,
                                        Leaves>;
    /// The line-space lookup at node entry (ntree_packet_lookup.h).
    using Lookup = PacketShaftLookup<kDense, Leaves>;

    PacketWalk(const NTreeView& view, PacketLookup lookup, const PacketRays& rays, const Ray* own,
               Leaves* const* leaves, TraceCounters& counters)
        : view_(view), tree_(*view.tree), ls_(view.line_spaces), rays_(rays), own_(own), leaves_(leaves),
          counters_(counters), eps_(0.25f * view.tree->margin), lookup_(lookup) {
        for (int l = 0; l < W; ++l) best_[l] = kInf;
    }

    void run(Mask lanes) {
        live_ = lanes;
        if (!tree_.empty()) visit(0, lanes);
    }

    /// Walks the subtree of inner node `index` with the rays of `lanes`, whose best t so far
    /// are `best` (a tile's packet, below a node where the tile spreads: ntree_tile_walk.h).
    void run_at(std::uint32_t index, Mask lanes, const float* best) {
        live_ = lanes;
        for (int l = 0; l < W; ++l) best_[l] = best[l];
        visit(index, lanes);
    }

private:
    Mask clip(const Vec3& lo, const Vec3& hi, Mask mask, VF& t_in, VF& t_out) const {
        return clip_lanes(rays_, lo, hi, eps_, Leaves::kAnyHit ? nullptr : best_, mask, t_in, t_out);
    }

    /// Enters an inner node with the rays of `mask`.
    void visit(std::uint32_t index, Mask mask) {
        const NTreeNode& node = tree_.nodes[index];
        VF t0, t1;
        mask = clip(node.lo, node.hi, mask & live_, t0, t1);
        if (mask && spread(node, mask, t0) > kPacketSpread) return alone(index, mask);
        if constexpr (kLineSpace)
            if (mask) mask = Lookup(tree_, ls_, rays_, lookup_, counters_).line_space(index, node, mask);
        if (!mask) return;
        if constexpr (kCount) counters_.node_visits += index == 0;  // other nodes count as cells of their parent
        walk_slices(index, node, mask, t0, t1);
    }

    /// The node's slices along the packet's major axis, front to back; in each, the union of
    /// the rays' footprints, every non-empty cell of it handed to the rays whose footprint
    /// holds it. A ray leaves the walk once its best t is at or before the end of its slice.
    // long by design: the packet's hot loop, read top to bottom (CONTRIBUTING.md, "Code").
    void walk_slices(std::uint32_t index, const NTreeNode& node, Mask mask, VF t0, VF t1) {
        // Across the major axis m, b is x where it can be, so that a row of cells along b is a
        // run of occupancy bits.
        const int n = tree_.n, m = rays_.major, b = m == 0 ? 1 : 0, c = 3 - m - b, s = rays_.sign;
        const int stride[3] = {1, n, n * n};
        const OccupancyWord* occ = tree_.occupancy_of(index);
        const VF om = load(rays_.org[m]), dm = load(rays_.dir[m]), inv_m = load(rays_.inv[m]);
        const VF ob = load(rays_.org[b]), db = load(rays_.dir[b]), oc = load(rays_.org[c]), dc = load(rays_.dir[c]);
        const VF base = (node.lo[m] - om) * inv_m, delta = node.cell[m] * inv_m;
        const VI k_first = slices_of(om, dm, t0, node.lo[m], node.inv_cell[m], n);
        const VI k_last = slices_of(om, dm, t1, node.lo[m], node.inv_cell[m], n);
        const VI walked = vector_of(mask);
        const int start = s > 0 ? hmin(walked ? k_first : VI{} + n) : hmax(walked ? k_first : VI{} - 1);
        const int end = s > 0 ? hmax(walked ? k_last : VI{} - 1) : hmin(walked ? k_last : VI{} + n);
        // A ray's cells where it leaves a slice are its cells where it enters the next (the
        // same float plane t); in its first slice, its cells at t0.
        VI ua = slices_of(ob, db, t0, node.lo[b], node.inv_cell[b], n);
        VI va = slices_of(oc, dc, t0, node.lo[c], node.inv_cell[c], n);
        const VI u_first = ua, v_first = va;
        for (int k = start; mask && (s > 0 ? k <= end : k >= end); k += s) {
            // Each ray's footprint in slice k: the cells between its points where it enters
            // and leaves the slice (clipped to its range in the node).
            mask &= ~lanes_of(s > 0 ? k_last < k : k_last > k);  // past their last slice
            const VF ta = vmax(t0, base + float(s > 0 ? k : k + 1) * delta);
            const VF tb = vmin(t1, base + float(s > 0 ? k + 1 : k) * delta);
            if constexpr (!Leaves::kAnyHit) mask &= ~lanes_of(load(best_) <= ta);  // done
            const VI starts = k_first == k;
            const Mask in_slice = mask & lanes_of(s > 0 ? k_first <= k : k_first >= k);
            if (!in_slice) continue;
            ua = starts ? u_first : ua;
            va = starts ? v_first : va;
            const VI ub = slices_of(ob, db, tb, node.lo[b], node.inv_cell[b], n);
            const VI vb = slices_of(oc, dc, tb, node.lo[c], node.inv_cell[c], n);
            const VI u0 = vmin(ua, ub), u1 = vmax(ua, ub), v0 = vmin(va, vb), v1 = vmax(va, vb);
            ua = ub;
            va = vb;
            const VI on = vector_of(in_slice);
            const int fu0 = hmin(on ? u0 : VI{} + n), fu1 = hmax(on ? u1 : VI{} - 1);
            const int fv0 = hmin(on ? v0 : VI{} + n), fv1 = hmax(on ? v1 : VI{} - 1);
            if constexpr (kCount) counters_.node_visits += std::uint64_t((fu1 - fu0 + 1) * (fv1 - fv0 + 1));
            // The footprint in the direction of the first ray, for an early best t.
            const int first = std::countr_zero(in_slice);
            const bool u_up = rays_.dir[b][first] >= 0.0f, v_up = rays_.dir[c][first] >= 0.0f;
            for (int vi = 0; vi <= fv1 - fv0; ++vi) {
                const int v = v_up ? fv0 + vi : fv1 - vi;
                const std::uint32_t row = std::uint32_t(k * stride[m] + v * stride[c] + fu0 * stride[b]);
                std::uint32_t run = occupied_run(occ, row, stride[b], fu1 - fu0 + 1);
                if (!run) continue;
                const VI in_v = (v0 <= v) & (v1 >= v);
                while (run) {  // the occupied cells of the row, in the ray's direction along b
                    const int ui = u_up ? std::countr_zero(run) : 31 - std::countl_zero(run);
                    run &= ~(std::uint32_t(1) << ui);
                    const int u = fu0 + ui;
                    const Mask rays = in_slice & live_ & lanes_of(in_v & (u0 <= u) & (u1 >= u));
                    if (!rays) continue;
                    const std::uint32_t idx = row + std::uint32_t(ui * stride[b]);
                    const NTreeChild child = tree_.children[tree_.slot_of(node, occ, idx)];
                    if (child.count == kInnerChild) {
                        visit(child.first, rays);
                    } else {
                        int cell[3];
                        cell[m] = k, cell[b] = u, cell[c] = v;
                        leaf(node, cell, child, rays);
                    }
                }
            }
            if constexpr (Leaves::kAnyHit) mask &= live_;
            else mask &= ~(in_slice & lanes_of(load(best_) <= tb));
        }
    }

    /// The cells of the node's face grid (across the major axis) the rays' entry points span.
    int spread(const NTreeNode& node, Mask mask, VF t0) const {
        FaceSpan span(tree_.n);
        span.add(rays_, node, tree_.n, mask, t0);
        return span.cells();
    }

    /// Each ray of `mask` walks the subtree of inner node `index` on its own, as the single-ray
    /// walk enters a child (ntree_walk.h): the same entry, lookup and steps.
    void alone(std::uint32_t index, Mask mask) {
        for_lanes(mask, [&](int l) {
            Leaves& lv = *leaves_[l];
            Alone(view_, own_[l], lv, counters_).run(index);
            if constexpr (Leaves::kAnyHit) live_ &= lv.occluded() ? ~(Mask(1) << l) : ~Mask(0);
            else best_[l] = lv.best_t();
            if constexpr (kCount) ++counters_.ray_walks;
        });
    }

    /// A leaf cell: each ray of `rays` that meets its (enlarged) box tests its primitives.
    void leaf(const NTreeNode& node, const int* cell, const NTreeChild& child, Mask rays) {
        Vec3 lo, hi;
        cell_box(node, cell, lo, hi);
        VF t_in, t_out;
        rays = clip(lo, hi, rays, t_in, t_out);
        for_lanes(rays, [&](int l) {
            Leaves& lv = *leaves_[l];
            const bool hit = lv(child.first, child.count, t_out[l]);
            if constexpr (Leaves::kAnyHit) live_ &= hit ? ~(Mask(1) << l) : ~Mask(0);
            else best_[l] = lv.best_t();
        });
    }

    const NTreeView& view_;
    const NTree& tree_;
    const LineSpaces* ls_;
    const PacketRays& rays_;
    const Ray* own_;  ///< ray l as given
    Leaves* const* leaves_;
    TraceCounters& counters_;
    const float eps_;
    const PacketLookup lookup_;
    Mask live_ = 0;  ///< rays still walking (any hit: not yet occluded)
    alignas(32) float best_[W];  ///< closest hit: each ray's best t so far
};

}  // namespace
}  // namespace lsb::ntree_packet
