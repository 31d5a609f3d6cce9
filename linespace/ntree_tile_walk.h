#pragma once
/// The tile walk (`packet=64`; ntree_packet.h; DESIGN.md, "Tiles of 64 rays"): 64 consecutive
/// rays, 8 packets of 8 lanes with one major axis and sign, walk the N-tree as one frustum, as
/// coherent grid traversal does (Wald et al. 2006). At a node the tile's frustum is the range
/// of its rays' lines on the node's two planes across the major axis; a slice's footprint is
/// the chords between them, the same few operations for 64 rays as for one. Every occupied
/// cell of it goes to all the tile's rays in the slice: a leaf to each ray whose slab test
/// meets the cell, an inner child to the tile walk again. Below a node whose entry points
/// spread too far, each packet of 8 walks on (ntree_packet_walk.h). With lookup=tile, one test
/// of the shafts the frustum crosses can skip a node for the whole tile (tile_skips). A part
/// of ntree_packet.cpp, in an unnamed namespace (ntree_packet_lanes.h says why).
#include <algorithm>
#include <bit>
#include <cstdint>

#include "core/leaf_loop.h"
#include "linespace/ntree_packet_lanes.h"
#include "linespace/ntree_packet_lookup.h"
#include "linespace/ntree_packet_walk.h"

namespace lsb::ntree_packet {
namespace {

constexpr int kTileGroups = kNTreeTileWidth / W;
using TileMask = std::uint64_t;

/// The lanes of packet g of a tile mask.
Mask group_of(TileMask mask, int g) { return Mask((mask >> (W * g)) & 0xffu); }

/// A tile's rays: its packets' lanes, every walked one with the tile's major axis and sign.
struct TileRays {
    PacketRays group[kTileGroups];
    int major = 0, sign = 1;
};

/// The axes across the major axis, in the walk's order: b is x where it can be.
void cross_axes(int m, int& b, int& c) { b = m == 0 ? 1 : 0, c = 3 - m - b; }

/// The tile's frustum in a node: along b and c (j = 0, 1), the least and largest coordinate
/// of its rays' lines on the node's two planes across the major axis, lo[j][0] on the lower.
/// Every line is linear in x, so between the planes each lies above the chord of the lows and
/// below that of the highs: the footprint of a slice costs the same for 64 rays as for one.
/// The points are the ones the single-ray lookup computes on those planes (the ray's own
/// direction, the same float operations), so lookup=tile's patches are its patches.
struct Frustum {
    float lo[2][2], hi[2][2];
    TileMask spans = 0;  ///< rays with tnear <= t on the exit plane and t on the entry plane <= tfar
};

float hmin(VF v) {
    float m = v[0];
    for (int l = 1; l < W; ++l) m = v[l] < m ? v[l] : m;
    return m;
}
float hmax(VF v) { return -hmin(-v); }

/// One tile's walk down the tree; leaves[i] (core/leaf_loop.h) tests the leaves of ray i.
template <bool kLineSpace, bool kDense, class Leaves>
class TileWalk {
public:
    static constexpr bool kCount = Leaves::kCounting;
    using Packet = PacketWalk<kLineSpace, kDense, Leaves>;
    using Lookup = PacketShaftLookup<kDense, Leaves>;

    TileWalk(const NTreeView& view, PacketLookup lookup, const TileRays& tile, const Ray* own, Leaves* const* leaves,
             TraceCounters& counters)
        : view_(view), tree_(*view.tree), ls_(view.line_spaces), tile_(tile), own_(own), leaves_(leaves),
          counters_(counters), eps_(0.25f * view.tree->margin), lookup_(lookup) {
        for (int i = 0; i < kNTreeTileWidth; ++i) best_[i] = kInf;
    }

    void run(TileMask lanes) {
        live_ = lanes;
        for (int g = 0; g < kTileGroups; ++g)
            if (const Mask m = group_of(lanes, g))
                scale_ = std::max(scale_, hmax(vector_of(m) ? load(tile_.group[g].scale) : VF{}));
        if (!tree_.empty()) visit(0, lanes);
    }

private:
    /// The rays of `mask` whose segment meets the (enlarged) box, and their t range in it:
    /// PacketWalk::clip packet by packet.
    TileMask clip(const Vec3& lo, const Vec3& hi, TileMask mask, VF* t_in, VF* t_out) const {
        TileMask out = 0;
        for (int g = 0; g < kTileGroups; ++g)
            if (const Mask m = group_of(mask, g))
                out |= TileMask(clip_lanes(tile_.group[g], lo, hi, eps_, Leaves::kAnyHit ? nullptr : best_ + W * g,
                                           m, t_in[g], t_out[g]))
                       << (W * g);
        return out;
    }

    /// Enters an inner node with the rays of `mask`.
    void visit(std::uint32_t index, TileMask mask) {
        const NTreeNode& node = tree_.nodes[index];
        VF t0[kTileGroups], t1[kTileGroups];
        mask = clip(node.lo, node.hi, mask & live_, t0, t1);
        if (!mask) return;
        if (spread(node, mask, t0) > kPacketSpread) return by_packets(index, mask);
        const Frustum f = frustum(node, mask);
        if constexpr (kLineSpace) {
            if (lookup_ == PacketLookup::kTile && tile_skips(index, node, mask, f)) return;
            for (int g = 0; g < kTileGroups; ++g)
                if (const Mask m = group_of(mask, g)) {
                    Lookup lookup(tree_, ls_, tile_.group[g], packet_lookup(), counters_);
                    const Mask kept = lookup.line_space(index, node, m);
                    mask &= ~(TileMask(m & ~kept) << (W * g));
                }
            if (!mask) return;
        }
        if constexpr (kCount) counters_.node_visits += index == 0;  // other nodes count as cells of their parent
        walk_slices(index, node, mask, t0, t1, f);
    }

    /// How the tile's packets ask a line space: lookup=tile's second step is lookup=packet.
    PacketLookup packet_lookup() const { return lookup_ == PacketLookup::kTile ? PacketLookup::kPacket : lookup_; }

    /// lookup=tile: true when one test shows that every ray of `mask` would skip the node, as its
    /// own lookup would (DESIGN.md, "Tiles of 64 rays"). Every ray's line crosses the node from
    /// the entry face to the exit face across the major axis (its points there inside the faces
    /// by a margin far above rounding), its segment spans the entry and exit, its scale is
    /// trusted, and its shaft is one of those between the rectangles of patches its points span
    /// on the two faces: if all of them (at most kTileShafts) are empty, so is each ray's.
    bool tile_skips(std::uint32_t index, const NTreeNode& node, TileMask mask, const Frustum& f) {
        const std::uint64_t* bits = ls_->of(index);
        if (!bits || !(scale_ <= ls_->max_ray_scale[node.depth]) || (mask & ~f.spans)) return false;
        const int n = tree_.n, m = tile_.major;
        int ax[2];
        cross_axes(m, ax[0], ax[1]);
        const float e = eps_ + 4.0f * kPointErrorBound * scale_;
        int lo[2][2], hi[2][2];  // [side][j]: the patches the points span
        int shafts = 1;
        for (int side = 0; side < 2; ++side)
            for (int j = 0; j < 2; ++j) {
                const int a = ax[j];
                if (!(f.lo[j][side] - e > node.lo[a] && f.hi[j][side] + e < node.hi[a])) return false;
                lo[side][j] = int(slice_of(f.lo[j][side], node.lo[a], node.inv_cell[a], n));
                hi[side][j] = int(slice_of(f.hi[j][side], node.lo[a], node.inv_cell[a], n));
                shafts *= hi[side][j] - lo[side][j] + 1;
            }
        if (shafts > kTileShafts) return false;
        // A face's patch is u * n + v, u along (m + 1) % 3 and v along (m + 2) % 3 (shaft.h).
        const int ju = ax[0] == (m + 1) % 3 ? 0 : 1, jv = 1 - ju;
        const int in = tile_.sign > 0 ? 0 : 1, out = 1 - in;
        const int face_in = face_of(m, in), face_out = face_of(m, out);
        std::uint64_t read = 0;
        bool empty = true;
        for (int ua = lo[in][ju]; empty && ua <= hi[in][ju]; ++ua)
            for (int va = lo[in][jv]; empty && va <= hi[in][jv]; ++va)
                for (int ub = lo[out][ju]; empty && ub <= hi[out][ju]; ++ub)
                    for (int vb = lo[out][jv]; empty && vb <= hi[out][jv]; ++vb) {
                        ++read;
                        empty = !shaft_bit(bits, shaft_of_faces(n, face_in, std::uint32_t(ua * n + va), face_out,
                                                                std::uint32_t(ub * n + vb)));
                    }
        if constexpr (kCount) {
            counters_.ls_lookups += read, ++counters_.tile_tests;
            if (empty) counters_.ls_skips += std::uint64_t(std::popcount(mask)), ++counters_.tile_skips;
        }
        return empty;
    }

    /// The cells of the node's face grid (across the major axis) the rays' entry points span.
    int spread(const NTreeNode& node, TileMask mask, const VF* t0) const {
        FaceSpan span(tree_.n);
        for (int g = 0; g < kTileGroups; ++g)
            if (const Mask m = group_of(mask, g)) span.add(tile_.group[g], node, tree_.n, m, t0[g]);
        return span.cells();
    }

    /// The frustum of the rays of `mask` in the node.
    Frustum frustum(const NTreeNode& node, TileMask mask) const {
        Frustum f;
        int ax[2];
        const int m = tile_.major;
        cross_axes(m, ax[0], ax[1]);
        const int entry = tile_.sign > 0 ? 0 : 1;
        VF t_entry[kTileGroups];
        for (int i = 0; i < 2; ++i) {
            const int side = i == 0 ? entry : 1 - entry;
            const float x = side == 0 ? node.lo[m] : node.hi[m];
            VF lo[2] = {VF{} + kInf, VF{} + kInf}, hi[2] = {VF{} - kInf, VF{} - kInf};
            for (int g = 0; g < kTileGroups; ++g) {
                const Mask gm = group_of(mask, g);
                if (!gm) continue;
                const PacketRays& p = tile_.group[g];
                const VI on = vector_of(gm);
                // clip_line's t on the plane (the major axis is never parallel: inv is line_inv)
                const VF t = (x - load(p.org[m])) * load(p.inv[m]);
                for (int j = 0; j < 2; ++j) {
                    const VF u = load(p.org[ax[j]]) + load(p.line_dir[ax[j]]) * t;  // patch_of_point's point
                    lo[j] = vmin(lo[j], on ? u : VF{} + kInf), hi[j] = vmax(hi[j], on ? u : VF{} - kInf);
                }
                if constexpr (kLineSpace) {
                    if (side == entry) t_entry[g] = t;
                    else f.spans |= TileMask(gm & lanes_of((load(p.tnear) <= t) & (t_entry[g] <= load(p.tfar))))
                                    << (W * g);
                }
            }
            for (int j = 0; j < 2; ++j) f.lo[j][side] = hmin(lo[j]), f.hi[j][side] = hmax(hi[j]);
        }
        return f;
    }

    /// The cells along axis `ax` (the frustum's j) slice k can touch: the chords between the
    /// node's planes at the slice's two planes, widened by the quarter margin (far above the
    /// rounding of the points and the chords, DESIGN.md), in cells.
    void footprint(const NTreeNode& node, const Frustum& f, int j, int ax, int k, int& lo, int& hi) const {
        const float n = float(tree_.n), l1 = float(k) / n, l2 = float(k + 1) / n;
        const float d_lo = f.lo[j][1] - f.lo[j][0], d_hi = f.hi[j][1] - f.hi[j][0];
        const float lo1 = f.lo[j][0] + d_lo * l1, lo2 = f.lo[j][0] + d_lo * l2;
        const float hi1 = f.hi[j][0] + d_hi * l1, hi2 = f.hi[j][0] + d_hi * l2;
        const float top = n - 1.0f;
        const auto cell = [&](float u) { return int(std::clamp((u - node.lo[ax]) * node.inv_cell[ax], 0.0f, top)); };
        lo = cell(std::min(lo1, lo2) - eps_);
        hi = cell(std::max(hi1, hi2) + eps_);
    }

    /// The node's slices along the major axis, front to back; in each, the frustum's footprint,
    /// every occupied cell of it handed to the tile's rays in the slice. A ray leaves the walk
    /// once its best t is at or before the end of its slice, as in PacketWalk::walk_slices.
    // long by design: the tile's hot loop, read top to bottom (CONTRIBUTING.md, "Code").
    void walk_slices(std::uint32_t index, const NTreeNode& node, TileMask mask, const VF* t0, const VF* t1,
                     const Frustum& f) {
        const int n = tree_.n, m = tile_.major, s = tile_.sign;
        int b, c;
        cross_axes(m, b, c);
        const int stride[3] = {1, n, n * n};
        const OccupancyWord* occ = tree_.occupancy_of(index);
        VF base[kTileGroups], delta[kTileGroups];
        VI k_first[kTileGroups], k_last[kTileGroups];
        int start = s > 0 ? n : -1, end = s > 0 ? -1 : n;
        for (int g = 0; g < kTileGroups; ++g) {
            const Mask gm = group_of(mask, g);
            if (!gm) continue;
            const PacketRays& p = tile_.group[g];
            const VF om = load(p.org[m]), dm = load(p.dir[m]), inv_m = load(p.inv[m]);
            base[g] = (node.lo[m] - om) * inv_m, delta[g] = node.cell[m] * inv_m;
            k_first[g] = slices_of(om, dm, t0[g], node.lo[m], node.inv_cell[m], n);
            k_last[g] = slices_of(om, dm, t1[g], node.lo[m], node.inv_cell[m], n);
            const VI walked = vector_of(gm);
            if (s > 0) {
                start = std::min(start, ntree_packet::hmin(walked ? k_first[g] : VI{} + n));
                end = std::max(end, hmax(walked ? k_last[g] : VI{} - 1));
            } else {
                start = std::max(start, hmax(walked ? k_first[g] : VI{} - 1));
                end = std::min(end, ntree_packet::hmin(walked ? k_last[g] : VI{} + n));
            }
        }
        // The footprint's rows in the direction of the tile's first ray, for an early best t.
        const int first = std::countr_zero(mask);
        const bool u_up = tile_.group[first / W].dir[b][first % W] >= 0.0f;
        const bool v_up = tile_.group[first / W].dir[c][first % W] >= 0.0f;
        for (int k = start; mask && (s > 0 ? k <= end : k >= end); k += s) {
            TileMask in_slice = 0;
            for (int g = 0; g < kTileGroups; ++g) {
                Mask gm = group_of(mask, g);
                if (!gm) continue;
                gm &= ~lanes_of(s > 0 ? k_last[g] < k : k_last[g] > k);  // past their last slice
                if constexpr (!Leaves::kAnyHit) {
                    const VF ta = vmax(t0[g], base[g] + float(s > 0 ? k : k + 1) * delta[g]);
                    gm &= ~lanes_of(load(best_ + W * g) <= ta);  // done
                }
                mask = (mask & ~(TileMask(0xffu) << (W * g))) | (TileMask(gm) << (W * g));
                in_slice |= TileMask(gm & lanes_of(s > 0 ? k_first[g] <= k : k_first[g] >= k)) << (W * g);
            }
            if (!in_slice) continue;
            int fu0, fu1, fv0, fv1;
            footprint(node, f, 0, b, k, fu0, fu1);
            footprint(node, f, 1, c, k, fv0, fv1);
            if constexpr (kCount) counters_.node_visits += std::uint64_t((fu1 - fu0 + 1) * (fv1 - fv0 + 1));
            for (int vi = 0; vi <= fv1 - fv0; ++vi) {
                const int v = v_up ? fv0 + vi : fv1 - vi;
                const std::uint32_t row = std::uint32_t(k * stride[m] + v * stride[c] + fu0 * stride[b]);
                std::uint32_t run = occupied_run(occ, row, stride[b], fu1 - fu0 + 1);
                while (run) {  // the occupied cells of the row, in the first ray's direction along b
                    const int ui = u_up ? std::countr_zero(run) : 31 - std::countl_zero(run);
                    run &= ~(std::uint32_t(1) << ui);
                    const TileMask rays = in_slice & live_;
                    if (!rays) break;
                    const std::uint32_t idx = row + std::uint32_t(ui * stride[b]);
                    const NTreeChild child = tree_.children[tree_.slot_of(node, occ, idx)];
                    if (child.count == kInnerChild) {
                        visit(child.first, rays);
                    } else {
                        int cell[3];
                        cell[m] = k, cell[b] = fu0 + ui, cell[c] = v;
                        leaf(node, cell, child, rays);
                    }
                }
            }
            if constexpr (Leaves::kAnyHit) {
                mask &= live_;
            } else {
                for (int g = 0; g < kTileGroups; ++g) {
                    const Mask gm = group_of(in_slice, g);
                    if (!gm) continue;
                    const VF tb = vmin(t1[g], base[g] + float(s > 0 ? k + 1 : k) * delta[g]);
                    mask &= ~(TileMask(gm & lanes_of(load(best_ + W * g) <= tb)) << (W * g));
                }
            }
        }
    }

    /// Each packet of `mask` walks the subtree of inner node `index` on (PacketWalk::run_at).
    void by_packets(std::uint32_t index, TileMask mask) {
        for (int g = 0; g < kTileGroups; ++g) {
            const Mask m = group_of(mask, g);
            if (!m) continue;
            Packet packet(view_, packet_lookup(), tile_.group[g], own_ + W * g, leaves_ + W * g, counters_);
            packet.run_at(index, m, best_ + W * g);
            for_lanes(m, [&](int l) { settle(W * g + l); });
        }
    }

    /// A leaf cell: each ray of `rays` that meets its (enlarged) box tests its primitives.
    void leaf(const NTreeNode& node, const int* cell, const NTreeChild& child, TileMask rays) {
        Vec3 lo, hi;
        cell_box(node, cell, lo, hi);
        VF t_in[kTileGroups], t_out[kTileGroups];
        rays = clip(lo, hi, rays, t_in, t_out);
        for (; rays; rays &= rays - 1) {
            const int i = std::countr_zero(rays);
            (*leaves_[i])(child.first, child.count, t_out[i / W][i % W]);
            settle(i);
        }
    }

    /// Ray i's best t, or whether it is still walking, from its leaf loop.
    void settle(int i) {
        const Leaves& lv = *leaves_[i];
        if constexpr (Leaves::kAnyHit) live_ &= lv.occluded() ? ~(TileMask(1) << i) : ~TileMask(0);
        else best_[i] = lv.best_t();
    }

    const NTreeView& view_;
    const NTree& tree_;
    const LineSpaces* ls_;
    const TileRays& tile_;
    const Ray* own_;  ///< ray i as given
    Leaves* const* leaves_;
    TraceCounters& counters_;
    const float eps_;
    const PacketLookup lookup_;
    TileMask live_ = 0;  ///< rays still walking (any hit: not yet occluded)
    float scale_ = 0;    ///< the largest scale (shaft.h's ray scale) of the tile's rays
    alignas(32) float best_[kNTreeTileWidth];  ///< closest hit: each ray's best t so far
};

}  // namespace
}  // namespace lsb::ntree_packet
