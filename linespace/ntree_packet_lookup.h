#pragma once
/// The packet walk's line-space lookup at node entry (ntree_packet.h, `lookup=ray|packet`):
/// per ray, the shaft the single-ray walk asks (ntree_walk.h, Traversal::enter), or all the
/// rays' shafts at once in lanes and one lookup where they are one shaft (DESIGN.md, "Packet
/// traversal", "The lookup per packet"). Both make the same skips. A part of ntree_packet.cpp,
/// in an unnamed namespace as it was there (ntree_packet_lanes.h says why).
#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>

#include "linespace/linespace_builder.h"
#include "linespace/ntree_packet_lanes.h"
#include "linespace/ntree_walk.h"
#include "linespace/shaft.h"

namespace lsb::ntree_packet {
namespace {

/// shaft_of_faces (shaft.h) in every lane, where face_a != face_b.
VI shafts_of_faces(int n, VI face_a, VI local_a, VI face_b, VI local_b) {
    const VI swap = face_a > face_b;  // the lower face first
    const VI fa = swap ? face_b : face_a, fb = swap ? face_a : face_b;
    const VI la = swap ? local_b : local_a, lb = swap ? local_a : local_b;
    const VI pair = 5 * fa - ((fa * (fa - 1)) >> 1) + (fb - fa - 1);  // face_pair_index
    const VI n2 = VI{} + n * n;
    return (pair * n2 + la) * n2 + lb;
}

/// A packet's lookup in the line space of a node it enters, made on the walk's state. On the
/// walk's parameters (kDense unread): one instantiation for each walk, called from one place,
/// so that it is inlined into the walk's visit as it was when it was the walk's own member.
template <bool kDense, class Leaves>
class PacketShaftLookup {
public:
    static constexpr bool kCount = Leaves::kCounting;

    PacketShaftLookup(const NTree& tree, const LineSpaces* ls, const PacketRays& rays, PacketLookup lookup,
                      TraceCounters& counters)
        : tree_(tree), ls_(ls), rays_(rays), counters_(counters), lookup_(lookup) {}

    /// The paper's lookup at node entry, per ray, as the single-ray walk makes it (the same
    /// entry and exit points, the same conditions): returns the rays whose shaft is not empty.
    Mask line_space(std::uint32_t index, const NTreeNode& node, Mask mask) {
        const std::uint64_t* bits = ls_->of(index);
        if (!bits) return mask;
        const float max_scale = ls_->max_ray_scale[node.depth];
        if (lookup_ == PacketLookup::kPacket) return packet_lookup(index, node, mask, bits, max_scale);
        std::uint32_t shared = kNoShaft;
        int asked = 0;
        bool same = true;
        for_lanes(mask, [&](int l) {
            if (!(rays_.scale[l] <= max_scale)) return;
            const std::uint32_t shaft = shaft_of_ray(index, node, l);
            if (shaft == kNoShaft) return;
            same = same && (asked == 0 || shaft == shared);
            shared = shaft;
            ++asked;
            if constexpr (kCount) ++counters_.ls_lookups;
            if (shaft_bit(bits, shaft)) return;
            if constexpr (kCount) ++counters_.ls_skips;
            mask &= ~(Mask(1) << l);
        });
        if constexpr (kCount)
            if (asked >= 2) ++counters_.shaft_groups, counters_.shared_shafts += same;
        return mask;
    }

private:
    /// lookup=packet: every ray's shaft in lanes (shafts_in_lanes); where all the rays that ask
    /// ask one shaft, one lookup decides the node for them, else each reads its own bit. The
    /// same shafts, so the same skips, as the per-ray lookups.
    Mask packet_lookup(std::uint32_t index, const NTreeNode& node, Mask mask, const std::uint64_t* bits,
                       float max_scale) {
        const Mask ask = mask & lanes_of(load(rays_.scale) <= max_scale);
        if (!ask) return mask;
        alignas(32) std::int32_t shaft[W];
        const Mask asked = shafts_in_lanes(index, node, ask, shaft);
        if (!asked) return mask;
        const int first = std::countr_zero(asked);
        const Mask same = asked & lanes_of(load(shaft) == shaft[first]);
        const int count = std::popcount(asked);
        if constexpr (kCount)
            if (count >= 2) ++counters_.shaft_groups, counters_.shared_shafts += same == asked;
        Mask empty = 0;
        if (same == asked) {
            if constexpr (kCount) ++counters_.ls_lookups;
            if (!shaft_bit(bits, std::uint32_t(shaft[first]))) empty = asked;
        } else {
            if constexpr (kCount) counters_.ls_lookups += std::uint64_t(count);
            for_lanes(asked, [&](int l) { empty |= Mask(!shaft_bit(bits, std::uint32_t(shaft[l]))) << l; });
        }
        if constexpr (kCount) counters_.ls_skips += std::uint64_t(std::popcount(empty));
        return mask & ~empty;
    }

    /// shaft_of_ray for the lanes of `mask` at once: shaft[l] for the returned lanes, the
    /// others make no lookup. The same float operations in the same order as clip_line and
    /// shaft_of_ray (std::min and std::max as b < a and a < b; the build contracts nothing,
    /// CMakeLists.txt), so every shaft is bit for bit the single-ray walk's. A lane with an
    /// axis the walk treats as parallel takes shaft_of_ray itself.
    Mask shafts_in_lanes(std::uint32_t index, const NTreeNode& node, Mask mask, std::int32_t* shaft) const {
        const auto smin = [](VF a, VF b) { return b < a ? b : a; };
        const auto smax = [](VF a, VF b) { return a < b ? b : a; };
        const int n = tree_.n;
        VF org[3], dir[3], t_near[3], t_far[3];
        VI step[3];
        VI parallel = VI{};
        for (int a = 0; a < 3; ++a) {
            org[a] = load(rays_.org[a]), dir[a] = load(rays_.line_dir[a]), step[a] = load(rays_.step[a]);
            const VF inv = load(rays_.line_inv[a]);
            const VF t_lo = (node.lo[a] - org[a]) * inv, t_hi = (node.hi[a] - org[a]) * inv;
            t_near[a] = smin(t_lo, t_hi), t_far[a] = smax(t_lo, t_hi);
            parallel |= step[a] == 0;
        }
        VF in = t_near[0], out = t_far[0];
        VI axis_in = VI{}, axis_out = VI{};
        for (int a = 1; a < 3; ++a) {
            axis_in = t_near[a] > in ? VI{} + a : axis_in;
            in = smax(in, t_near[a]);
            axis_out = t_far[a] < out ? VI{} + a : axis_out;
            out = smin(out, t_far[a]);
        }
        const VF t0 = smax(in, load(rays_.tnear)), t1 = smin(out, load(rays_.tfar));
        // slices_of gives slice_of's and Traversal::enter's cells for every number (its clamp
        // differs from std::clamp only on -0, which truncates to the same 0), and 0 for NaN (only
        // in lanes that ask nothing), so that no lane's index arithmetic overflows.
        VI cell[3], patch_in[3], patch_out[3];
        for (int a = 0; a < 3; ++a) {
            cell[a] = slices_of(org[a], dir[a], t0, node.lo[a], node.inv_cell[a], n);
            patch_in[a] = slices_of(org[a], dir[a], in, node.lo[a], node.inv_cell[a], n);
            patch_out[a] = slices_of(org[a], dir[a], out, node.lo[a], node.inv_cell[a], n);
        }
        const auto pick = [](const VI* v, VI axis) { return axis == 0 ? v[0] : (axis == 1 ? v[1] : v[2]); };
        const auto local = [&](const VI* v, VI axis) {  // patch_of_point: u along (a + 1) % 3, v along (a + 2) % 3
            const VI u = axis == 0 ? v[1] : (axis == 1 ? v[2] : v[0]);
            const VI w = axis == 0 ? v[2] : (axis == 1 ? v[0] : v[1]);
            return u * n + w;
        };
        const VI face_a = 2 * axis_in + (pick(step, axis_in) > 0 ? VI{} : VI{} + 1);
        const VI face_b = 2 * axis_out + (pick(step, axis_out) > 0 ? VI{} + 1 : VI{});
        const VI lanes_shaft = shafts_of_faces(n, face_a, local(patch_in, axis_in), face_b, local(patch_out, axis_out));
        std::memcpy(shaft, &lanes_shaft, sizeof(VI));
        alignas(32) std::int32_t first[W];
        const VI first_cell = cell[0] + n * (cell[1] + n * cell[2]);  // cell_index
        std::memcpy(first, &first_cell, sizeof(VI));
        const Mask simd = mask & ~lanes_of(parallel);
        Mask asked = simd & lanes_of((t0 <= t1) & (face_a != face_b));
        const OccupancyWord* occ = tree_.occupancy_of(index);
        for_lanes(asked, [&](int l) { asked &= ~(Mask(NTree::is_occupied(occ, std::uint32_t(first[l]))) << l); });
        for_lanes(mask & ~simd, [&](int l) {
            const std::uint32_t s = shaft_of_ray(index, node, l);
            if (s != kNoShaft) shaft[l] = std::int32_t(s), asked |= Mask(1) << l;
        });
        return asked;
    }

    /// The shaft ray l looks up on entering the node, or kNoShaft where the single-ray walk
    /// makes no lookup (it misses the exact box, its first cell is not empty, or it enters and
    /// leaves through one face): ntree_walk.h, Traversal::enter, lane by lane.
    std::uint32_t shaft_of_ray(std::uint32_t index, const NTreeNode& node, int l) const {
        Vec3 org, dir, inv;
        int step[3];
        for (int a = 0; a < 3; ++a)
            org[a] = rays_.org[a][l], dir[a] = rays_.line_dir[a][l], inv[a] = rays_.line_inv[a][l],
            step[a] = rays_.step[a][l];
        const ntree_walk::LineClip line =
            ntree_walk::clip_line(node, org, inv, step, step[0] == 0 || step[1] == 0 || step[2] == 0);
        const float t0 = std::max(line.in, rays_.tnear[l]), t1 = std::min(line.out, rays_.tfar[l]);
        if (!(t0 <= t1)) return kNoShaft;
        int first[3];
        for (int a = 0; a < 3; ++a) {
            const float f = (org[a] + t0 * dir[a] - node.lo[a]) * node.inv_cell[a];
            first[a] = int(std::clamp(f, 0.0f, float(tree_.n - 1)));
        }
        if (NTree::is_occupied(tree_.occupancy_of(index), cell_index(tree_.n, first[0], first[1], first[2])))
            return kNoShaft;
        const int face_in = face_of(line.axis_in, step[line.axis_in] > 0 ? 0 : 1);
        const int face_out = face_of(line.axis_out, step[line.axis_out] > 0 ? 1 : 0);
        if (face_in == face_out) return kNoShaft;
        return shaft_of_segment(tree_.n, face_in, line.in, face_out, line.out, org, dir, node.lo, node.inv_cell);
    }

    const NTree& tree_;
    const LineSpaces* ls_;
    const PacketRays& rays_;
    TraceCounters& counters_;
    const PacketLookup lookup_;
};

}  // namespace
}  // namespace lsb::ntree_packet
