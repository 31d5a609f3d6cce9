#include "linespace/ntree_packet.h"

#include <algorithm>
#include <bit>
#include <cstring>
#include <cmath>
#include <limits>
#include <new>
#include <type_traits>
#include <stdexcept>
#include <vector>

#include "core/leaf_loop.h"
#if defined(__AVX2__)
#include <immintrin.h>
#endif
#include "linespace/ntree_walk.h"
#include "linespace/shaft.h"

namespace lsb {
namespace {

constexpr int W = kNTreePacketWidth;
constexpr float kInf = std::numeric_limits<float>::infinity();
using Mask = std::uint32_t;

/// The lanes of a mask, lowest first.
template <class F>
void for_lanes(Mask mask, F&& f) {
    for (; mask; mask &= mask - 1) f(std::countr_zero(mask));
}

/// A packet's rays as lanes. `dir` is the walk's direction: a component at most 2^-40 of the
/// largest is 0 (walked as parallel, as the single-ray walk does); `line_dir` and `line_inv`
/// are the ray's own, which the line-space lookup reads as the single-ray walk does.
struct PacketRays {
    alignas(32) float org[3][W], dir[3][W], inv[3][W], line_dir[3][W], line_inv[3][W];
    alignas(32) float tnear[W], tfar[W], scale[W];
    alignas(32) std::int32_t parallel[3][W];  ///< -1 where the walk treats the axis as parallel
    alignas(32) std::int32_t step[3][W];
    int major = 0;  ///< the axis the packet steps along
    int sign = 1;   ///< every walked ray's direction along it has this sign
};

/// Eight lanes, as GCC's vector extensions (AVX2 where the ISA pin has it).
using VF = float __attribute__((vector_size(4 * W)));
using VI = std::int32_t __attribute__((vector_size(4 * W)));

VF load(const float* p) {
    VF v;
    std::memcpy(&v, p, sizeof v);
    return v;
}
VI load(const std::int32_t* p) {
    VI v;
    std::memcpy(&v, p, sizeof v);
    return v;
}
VF vmin(VF a, VF b) { return a < b ? a : b; }
VF vmax(VF a, VF b) { return a > b ? a : b; }
VI vmin(VI a, VI b) { return a < b ? a : b; }
VI vmax(VI a, VI b) { return a > b ? a : b; }
/// The lanes where a comparison's result is true (-1).
Mask lanes_of(VI m) {
#if defined(__AVX2__)
    return Mask(_mm256_movemask_ps(_mm256_castsi256_ps(__m256i(m))));
#else
    Mask out = 0;
    for (int l = 0; l < W; ++l) out |= Mask(m[l] != 0) << l;
    return out;
#endif
}
/// -1 in the lanes of `mask`.
VI vector_of(Mask mask) {
    const VI bit = {1, 2, 4, 8, 16, 32, 64, 128};
    return (bit & std::int32_t(mask)) != 0;
}
/// slice_of (shaft.h) in every lane: the slice of the coordinate o + t d.
VI slices_of(VF o, VF d, VF t, float lo, float inv_cell, int n) {
    const VF f = (o + t * d - lo) * inv_cell;
    return __builtin_convertvector(vmin(vmax(f, VF{} + 0.0f), VF{} + float(n - 1)), VI);
}
/// The smallest lane, by shuffles (AVX2) or a loop; the largest is the smallest of the negated.
int hmin(VI v) {
#if defined(__AVX2__)
    __m256i x = __m256i(v);
    x = _mm256_min_epi32(x, _mm256_permute2x128_si256(x, x, 1));
    x = _mm256_min_epi32(x, _mm256_shuffle_epi32(x, 0x4e));
    x = _mm256_min_epi32(x, _mm256_shuffle_epi32(x, 0xb1));
    return _mm256_cvtsi256_si32(x);
#else
    int m = v[0];
    for (int l = 1; l < W; ++l) m = std::min(m, int(v[l]));
    return m;
#endif
}
int hmax(VI v) { return -hmin(-v); }  // lanes are cell indices, -1 or n: no overflow

/// shaft_of_faces (shaft.h) in every lane, where face_a != face_b.
VI shafts_of_faces(int n, VI face_a, VI local_a, VI face_b, VI local_b) {
    const VI swap = face_a > face_b;  // the lower face first
    const VI fa = swap ? face_b : face_a, fb = swap ? face_a : face_b;
    const VI la = swap ? local_b : local_a, lb = swap ? local_a : local_b;
    const VI pair = 5 * fa - ((fa * (fa - 1)) >> 1) + (fb - fa - 1);  // face_pair_index
    const VI n2 = VI{} + n * n;
    return (pair * n2 + la) * n2 + lb;
}

/// The rays of a group as lanes: what a Ray holds, one vector per field (rays past the group's
/// count copy its first).
struct GroupLanes {
    VF org[3], tnear, dir[3], tfar;
};

GroupLanes transpose(const Ray* rays, int count) {
    static_assert(sizeof(Ray) == 8 * sizeof(float) && W == 8, "a Ray is one row of eight floats");
    GroupLanes g;
#if defined(__AVX2__)
    // The 8 x 8 transpose of the rays' rows (org.xyz, tnear, dir.xyz, tfar) into columns.
    __m256 r[W];
    for (int l = 0; l < W; ++l) r[l] = _mm256_loadu_ps(&rays[l < count ? l : 0].org.x);
    __m256 t[W], u[W];
    for (int i = 0; i < W; i += 2) t[i] = _mm256_unpacklo_ps(r[i], r[i + 1]), t[i + 1] = _mm256_unpackhi_ps(r[i], r[i + 1]);
    for (int i = 0; i < W; i += 4)
        for (int j = 0; j < 2; ++j) {
            u[i + j] = _mm256_shuffle_ps(t[i + j], t[i + j + 2], 0x44);
            u[i + j + 2] = _mm256_shuffle_ps(t[i + j], t[i + j + 2], 0xee);
        }
    // u[0], u[2], u[1], u[3] hold fields 0, 1, 2, 3 of rays 0-3 in their low halves and fields
    // 4, 5, 6, 7 in their high halves; u[4..7] the same of rays 4-7, joined by the last step.
    const int order[4] = {0, 2, 1, 3};
    VF col[W];
    for (int f = 0; f < 4; ++f) {
        col[f] = VF(_mm256_permute2f128_ps(u[order[f]], u[order[f] + 4], 0x20));
        col[f + 4] = VF(_mm256_permute2f128_ps(u[order[f]], u[order[f] + 4], 0x31));
    }
#else
    VF col[W];
    for (int l = 0; l < W; ++l) {
        float f[W];
        std::memcpy(f, &rays[l < count ? l : 0], sizeof f);
        for (int k = 0; k < W; ++k) col[k][l] = f[k];
    }
#endif
    for (int a = 0; a < 3; ++a) g.org[a] = col[a], g.dir[a] = col[4 + a];
    g.tnear = col[3];
    g.tfar = col[7];
    return g;
}

VF vabs(VF x) { return x < 0.0f ? -x : x; }
VF max_abs(const VF* v) { return vmax(vabs(v[0]), vmax(vabs(v[1]), vabs(v[2]))); }

/// Which rays of a group of `count` walk together (bit i: ray i); 0 when fewer than
/// kPacketMinRays can. They must be near, start within one root cell of a reference ray (max
/// norm) and point within kPacketCone of it, with the sign of its major axis along it. The
/// reference is the one of the first three candidates that gathers the most (a group of shadow
/// rays to several lights takes the rays to one of them); a reference that gathers only itself
/// ends the search (an incoherent group). In lanes, on the rays before any is
/// prepared, so that an incoherent group costs little more than its single-ray walk.
Mask choose_lanes(const Scene& scene, const NTree& tree, const GroupLanes& g, int count, int& major, int& sign) {
    const float reach = max_component(tree.root_box.extent()) / float(tree.n);
    const Mask valid = (Mask(1) << count) - 1u;
    const Mask near = valid & lanes_of(max_abs(g.org) <= scene.far_rays.threshold());
    const VF dd = g.dir[0] * g.dir[0] + g.dir[1] * g.dir[1] + g.dir[2] * g.dir[2];
    const VF negligible = max_abs(g.dir) * 0x1p-40f;
    Mask best = 0, tried = 0;
    bool lonely = false;
    for (int attempt = 0; attempt < 3 && !lonely; ++attempt) {
        const Mask candidates = near & ~tried & ~best;
        if (std::popcount(candidates) < kPacketMinRays) break;
        const int ref = std::countr_zero(candidates);
        tried |= Mask(1) << ref;
        const float e[3] = {g.dir[0][ref], g.dir[1][ref], g.dir[2][ref]};
        const float ae[3] = {std::fabs(e[0]), std::fabs(e[1]), std::fabs(e[2])};
        const int axis = ae[0] >= ae[1] && ae[0] >= ae[2] ? 0 : (ae[1] >= ae[2] ? 1 : 2);
        const bool up = e[axis] > 0.0f;
        const float ee = e[0] * e[0] + e[1] * e[1] + e[2] * e[2];
        const VF de = g.dir[0] * e[0] + g.dir[1] * e[1] + g.dir[2] * e[2];
        const VF d_axis = g.dir[axis];
        const VI along = (vabs(d_axis) > negligible) & (up ? d_axis > 0.0f : d_axis <= 0.0f);
        const VF gap = vmax(vabs(g.org[0] - g.org[0][ref]),
                            vmax(vabs(g.org[1] - g.org[1][ref]), vabs(g.org[2] - g.org[2][ref])));
        const VI cone = (de > 0.0f) & (de * de >= (kPacketCone * kPacketCone) * dd * ee);
        const Mask lanes = near & lanes_of(along & (gap <= reach) & cone);
        lonely = std::popcount(lanes) <= 1;
        if (std::popcount(lanes) > std::popcount(best)) best = lanes, major = axis, sign = up ? 1 : -1;
    }
    return std::popcount(best) < kPacketMinRays ? 0 : best;
}

/// The packet's lanes from the group's (the lanes outside `lanes` copy a walked one).
void fill_packet(const NTree& tree, const GroupLanes& g, Mask lanes, PacketRays& p) {
    const int any = std::countr_zero(lanes);
    const VI walked = vector_of(lanes);
    const auto keep = [&](VF v) { return walked ? v : VF{} + v[any]; };
    const VF negligible = max_abs(g.dir) * 0x1p-40f;
    VF org[3];
    for (int a = 0; a < 3; ++a) {
        org[a] = keep(g.org[a]);
        const VF d = keep(g.dir[a]);
        const VI parallel = vabs(d) <= keep(negligible);
        const VF inv = 1.0f / d;
        const VF zero = VF{};
        std::memcpy(p.org[a], &org[a], sizeof(VF));
        const VF dir = parallel ? zero : d, walk_inv = parallel ? zero : inv;  // walk_inv unused where parallel
        std::memcpy(p.dir[a], &dir, sizeof(VF));
        std::memcpy(p.inv[a], &walk_inv, sizeof(VF));
        std::memcpy(p.parallel[a], &parallel, sizeof(VI));
        std::memcpy(p.line_dir[a], &d, sizeof(VF));
        std::memcpy(p.line_inv[a], &inv, sizeof(VF));
        const VI step = parallel ? VI{} : (d > 0.0f ? VI{} + 1 : VI{} - 1);
        std::memcpy(p.step[a], &step, sizeof(VI));
    }
    const VF tnear = keep(g.tnear), tfar = keep(g.tfar), scale = max_abs(org) + tree.root_max_abs;
    std::memcpy(p.tnear, &tnear, sizeof(VF));
    std::memcpy(p.tfar, &tfar, sizeof(VF));
    std::memcpy(p.scale, &scale, sizeof(VF));
}

/// One packet's walk down the tree; leaves[l] (core/leaf_loop.h) tests the leaves of ray l.
template <bool kLineSpace, bool kDense, class Leaves>
class PacketWalk {
public:
    static constexpr bool kCount = Leaves::kCounting;
    /// The single-ray walk a ray takes alone below a node where the packet spreads.
    using Alone = ntree_walk::Traversal<kLineSpace ? ntree_walk::Mode::kPaper : ntree_walk::Mode::kPlain, kDense, false,
                                        Leaves>;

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

private:
    /// The lanes of `mask` whose segment meets the box enlarged by a quarter of the binning
    /// margin (and, for closest hit, enters it before the ray's best t), with their t range
    /// in it. The enlargement is far above the rounding of the slab test and keeps the test
    /// conservative: a ray that passes through the exact box always passes (DESIGN.md).
    Mask clip(const Vec3& lo, const Vec3& hi, Mask mask, VF& t_in, VF& t_out) const {
        VF tn = load(rays_.tnear), tf = load(rays_.tfar);
        VI inside = VI{} - 1;
        for (int a = 0; a < 3; ++a) {
            const float lo_a = lo[a] - eps_, hi_a = hi[a] + eps_;
            const VF o = load(rays_.org[a]), inv = load(rays_.inv[a]);
            const VI parallel = load(rays_.parallel[a]);
            const VF t_lo = (lo_a - o) * inv, t_hi = (hi_a - o) * inv;
            tn = parallel ? tn : vmax(tn, vmin(t_lo, t_hi));
            tf = parallel ? tf : vmin(tf, vmax(t_lo, t_hi));
            inside &= ~parallel | ((o >= lo_a) & (o <= hi_a));
        }
        VI ok = inside & (tn <= tf);
        if constexpr (!Leaves::kAnyHit) ok &= tn < load(best_);
        t_in = tn;
        t_out = tf;
        return mask & lanes_of(ok);
    }

    /// Enters an inner node with the rays of `mask`.
    void visit(std::uint32_t index, Mask mask) {
        const NTreeNode& node = tree_.nodes[index];
        VF t0, t1;
        mask = clip(node.lo, node.hi, mask & live_, t0, t1);
        if (mask && spread(node, mask, t0) > kPacketSpread) return alone(index, mask);
        if constexpr (kLineSpace)
            if (mask) mask = line_space(index, node, mask);
        if (!mask) return;
        if constexpr (kCount) counters_.node_visits += index == 0;  // other nodes count as cells of their parent
        walk_slices(index, node, mask, t0, t1);
    }

    /// The node's slices along the packet's major axis, front to back; in each, the union of
    /// the rays' footprints, every non-empty cell of it handed to the rays whose footprint
    /// holds it. A ray leaves the walk once its best t is at or before the end of its slice.
    // long by design: the packet's hot loop, read top to bottom (STYLE.md).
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

    /// Bit i: cell first + i * stride of the node is occupied, for i < count (count <= 16).
    static std::uint32_t occupied_run(const OccupancyWord* occ, std::uint32_t first, int stride, int count) {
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

    /// The cells of the node's face grid (across the major axis) the rays' entry points span.
    int spread(const NTreeNode& node, Mask mask, VF t0) const {
        const int n = tree_.n, b = (rays_.major + 1) % 3, c = 3 - rays_.major - b;
        const VI on = vector_of(mask);
        const VI u = slices_of(load(rays_.org[b]), load(rays_.dir[b]), t0, node.lo[b], node.inv_cell[b], n);
        const VI v = slices_of(load(rays_.org[c]), load(rays_.dir[c]), t0, node.lo[c], node.inv_cell[c], n);
        const int du = hmax(on ? u : VI{} - 1) - hmin(on ? u : VI{} + n);
        const int dv = hmax(on ? v : VI{} - 1) - hmin(on ? v : VI{} + n);
        return (du + 1) * (dv + 1);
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
        // lo + c * cell is within a few ulps of the exact box (child_box), far inside the
        // quarter margin clip() adds.
        Vec3 lo, hi;
        for (int a = 0; a < 3; ++a) lo[a] = node.lo[a] + float(cell[a]) * node.cell[a], hi[a] = lo[a] + node.cell[a];
        VF t_in, t_out;
        rays = clip(lo, hi, rays, t_in, t_out);
        for_lanes(rays, [&](int l) {
            Leaves& lv = *leaves_[l];
            const bool hit = lv(child.first, child.count, t_out[l]);
            if constexpr (Leaves::kAnyHit) live_ &= hit ? ~(Mask(1) << l) : ~Mask(0);
            else best_[l] = lv.best_t();
        });
    }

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

/// The rays of a chunk a packet could not take, traced one by one by the single-ray walk
/// after the packets: copied together so that one call traces them.
struct AloneRays {
    std::vector<Ray> rays;
    std::vector<std::uint32_t> index;
    void add(const Ray& r, std::uint32_t i) { rays.push_back(r), index.push_back(i); }
};

/// A group's choice: the rays that walk together and the packet's major axis and sign.
struct Choice {
    Mask lanes = 0;
    int major = 0, sign = 1;
};

/// Traces the packet of rays[first, first + count) (count <= W) that `choice` names; the
/// group's other rays go into `alone`. `answer(l, leaves)` stores ray first + l's answer.
template <bool kLineSpace, bool kDense, class Leaves, class Answer>
void trace_packet(const NTreeView& view, PacketLookup lookup, const LeafData& leaf, std::span<const Ray> rays,
                  std::size_t first, int count, const Choice& choice, std::vector<PartTally>* tallies,
                  TraceCounters& sum, AloneRays& alone, Answer&& answer) {
    const Scene& scene = *view.scene;
    const Ray* r = rays.data() + first;
    const Mask lanes = choice.lanes;
    for (int l = 0; l < count; ++l)
        if (!((lanes >> l) & 1u)) alone.add(r[l], std::uint32_t(first) + std::uint32_t(l));
    if (!lanes) return;
    PacketRays packet;
    packet.major = choice.major;
    packet.sign = choice.sign;
    fill_packet(*view.tree, transpose(r, count), lanes, packet);
    // Raw storage, constructed lane by lane: an array of std::optional was cleared whole
    // (a memset of kilobytes per packet).
    static_assert(std::is_trivially_destructible_v<PreparedRay> && std::is_trivially_destructible_v<Leaves>);
    alignas(PreparedRay) unsigned char prepared[W][sizeof(PreparedRay)];
    alignas(Leaves) unsigned char storage[W][sizeof(Leaves)];
    Leaves* leaves[W] = {};
    for_lanes(lanes, [&](int l) {
        PartTally* tally = nullptr;
        if constexpr (Leaves::kCounting) tally = &(*tallies)[std::size_t(l)], tally->begin_ray();
        const PreparedRay* pr = new (prepared[l]) PreparedRay(scene, r[l]);
        leaves[l] = new (storage[l]) Leaves(scene, leaf, *pr, tally);
    });
    PacketWalk<kLineSpace, kDense, Leaves>(view, lookup, packet, r, leaves, sum).run(lanes);
    for_lanes(lanes, [&](int l) {
        if constexpr (Leaves::kCounting) sum.prim_tests += leaves[l]->prim_tests();
        answer(l, *leaves[l]);
    });
    if constexpr (Leaves::kCounting) ++sum.packets, sum.packet_rays += std::uint64_t(std::popcount(lanes));
}

/// Packets of W consecutive rays, then the single-ray walk for the rays no packet took (all
/// of them in place, with no copy, when no group formed a packet).
template <bool kLineSpace, bool kDense, class Leaves, class Answer, class Alone>
void trace_packets(const NTreeView& view, PacketLookup lookup, std::span<const Ray> rays, TraceCounters* counters,
                   Answer&& answer, Alone&& alone_walk) {
    const std::size_t groups = (rays.size() + W - 1) / W;
    std::vector<Choice> choices(groups);
    bool any = false;
    for (std::size_t g = 0; g < groups; ++g) {
        const std::size_t first = g * W;
        const int count = int(std::min<std::size_t>(W, rays.size() - first));
        Choice& c = choices[g];
        c.lanes = choose_lanes(*view.scene, *view.tree, transpose(rays.data() + first, count), count, c.major, c.sign);
        any = any || c.lanes != 0;
    }
    TraceCounters sum;
    if (!any) {
        alone_walk(nullptr, counters);
        if constexpr (Leaves::kCounting) sum.alone_rays += rays.size(), *counters += sum;
        return;
    }
    const LeafData leaf = view.tree->leaf_data();
    std::vector<std::uintptr_t> lines[W];
    std::vector<PartTally> tallies;
    if constexpr (Leaves::kCounting)
        for (auto& l : lines) tallies.emplace_back(*view.scene, l);
    AloneRays alone;
    alone.rays.reserve(rays.size());
    alone.index.reserve(rays.size());
    for (std::size_t g = 0; g < groups; ++g) {
        const std::size_t first = g * W;
        const int count = int(std::min<std::size_t>(W, rays.size() - first));
        trace_packet<kLineSpace, kDense, Leaves>(view, lookup, leaf, rays, first, count, choices[g], &tallies, sum,
                                                 alone, [&](int l, const Leaves& lv) { answer(first + std::size_t(l), lv); });
    }
    if (!alone.rays.empty()) alone_walk(&alone, counters);
    if constexpr (Leaves::kCounting) sum.alone_rays += alone.rays.size(), *counters += sum;
}

template <bool kLineSpace, template <bool> class Leaves, class Trace>
void with_layout(const NTreeView& view, TraceCounters* counters, Trace&& trace) {
    const bool dense = view.tree->dense;
    if (counters) dense ? trace.template operator()<kLineSpace, true, Leaves<true>>()
                        : trace.template operator()<kLineSpace, false, Leaves<true>>();
    else dense ? trace.template operator()<kLineSpace, true, Leaves<false>>()
               : trace.template operator()<kLineSpace, false, Leaves<false>>();
}

/// Runs `trace<kLineSpace, kDense, Leaves>()` with the kernel of the view.
template <template <bool> class Leaves, class Trace>
void with_kernel(const NTreeView& view, TraceCounters* counters, Trace&& trace) {
    if (view.table || view.expansion || view.approx_depth > 0)
        throw std::logic_error("packet traversal: the shaft table, cell expansion and approx are not supported");
    if (view.line_spaces) with_layout<true, Leaves>(view, counters, trace);
    else with_layout<false, Leaves>(view, counters, trace);
}

}  // namespace

void ntree_packet_intersect(const NTreeView& view, std::span<const Ray> rays, std::span<Hit> hits,
                            TraceCounters* counters, PacketLookup lookup) {
    with_kernel<ClosestHitLeaves>(view, counters, [&]<bool kLineSpace, bool kDense, class Leaves>() {
        trace_packets<kLineSpace, kDense, Leaves>(
            view, lookup, rays, counters, [&](std::size_t i, const Leaves& lv) { hits[i] = lv.hit(); },
            [&](const AloneRays* alone, TraceCounters* c) {
                if (!alone) return ntree_intersect(view, rays, hits, c);
                std::vector<Hit> out(alone->rays.size());
                ntree_intersect(view, alone->rays, out, c);
                for (std::size_t j = 0; j < out.size(); ++j) hits[alone->index[j]] = out[j];
            });
    });
}

void ntree_packet_occluded(const NTreeView& view, std::span<const Ray> rays, std::span<std::uint8_t> occluded,
                           TraceCounters* counters, PacketLookup lookup) {
    with_kernel<AnyHitLeaves>(view, counters, [&]<bool kLineSpace, bool kDense, class Leaves>() {
        trace_packets<kLineSpace, kDense, Leaves>(
            view, lookup, rays, counters, [&](std::size_t i, const Leaves& lv) { occluded[i] = lv.occluded() ? 1 : 0; },
            [&](const AloneRays* alone, TraceCounters* c) {
                if (!alone) return ntree_occluded(view, rays, occluded, c);
                std::vector<std::uint8_t> out(alone->rays.size());
                ntree_occluded(view, alone->rays, out, c);
                for (std::size_t j = 0; j < out.size(); ++j) occluded[alone->index[j]] = out[j];
            });
    });
}

}  // namespace lsb
