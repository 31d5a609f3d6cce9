#pragma once
/// The shared intersectors' first test, one block of eight slots at a time (AVX2), shared by
/// every in-house structure's leaf loop; the block's rows (core/leaf_blocks.h) are loaded whole,
/// not gathered by id. A lane is rejected only where the scalar intersector
/// rejects the same primitive at the same point, computed with the same float operations in
/// the same order (no FMA: the build uses -ffp-contract=off), so dropping it cannot change a
/// result; every other lane is decided by the scalar intersector itself (primitive.h), which
/// keeps every structure bit for bit equal to bruteforce.
///   triangle (triangle.h): the edge functions u, v, e are all non-zero and of mixed signs;
///   sphere (sphere.h): the discriminant is negative or NaN.
/// Without AVX2 the same operations run lane by lane (PortableFilter): the same lanes kept,
/// the same counts, only dearer.
#include <algorithm>
#include <bit>
#include <cstdint>

#if defined(__AVX2__)
#include <immintrin.h>
#endif

#include "core/leaf_blocks.h"
#include "core/primitive.h"

namespace lsb {

/// The pre-test one lane at a time: the float operations of CandidateFilter's AVX2 lanes in the
/// same order, so that it keeps the same lanes bit for bit (tests/test_leaf_blocks.cpp holds
/// the two to each other). What a build without AVX2 runs.
class PortableFilter {
public:
    PortableFilter(const Scene& scene, const PreparedRay& pr) : triangle_count_(scene.triangle_count()) {
        const WatertightRay& w = pr.watertight;
        k_[0] = w.kx, k_[1] = w.ky, k_[2] = w.kz;
        const float org[3] = {w.org.x, w.org.y, w.org.z};
        for (int i = 0; i < 3; ++i) org_k_[i] = org[k_[i]];
        sx_ = w.sx, sy_ = w.sy;
        const Ray& r = pr.frame;  // the origin the scalar tests compute from (primitive.h)
        for (int k = 0; k < 3; ++k) org_[k] = r.org[k], dir_[k] = r.dir[k];
        dir_dot_ = dot(r.dir, r.dir);
    }

    /// CandidateFilter::maybe_hit.
    std::uint32_t maybe_hit(const PrimBlock& block, std::uint32_t lanes) const {
        std::uint32_t keep = 0;
        for (std::uint32_t i = 0; i < kBlockLanes; ++i) {
            const std::uint32_t id = block.id[i];
            if (!((lanes >> i) & 1u) || id == kNoHit) continue;
            keep |= std::uint32_t(id < triangle_count_ ? triangle_lane(block, i) : sphere_lane(block, i)) << i;
        }
        return keep;
    }

private:
    bool triangle_lane(const PrimBlock& block, std::uint32_t i) const {
        float px[3], py[3];
        for (int v = 0; v < 3; ++v) {
            const float kx = block.row[3 * v + k_[0]][i] - org_k_[0], ky = block.row[3 * v + k_[1]][i] - org_k_[1];
            const float kz = block.row[3 * v + k_[2]][i] - org_k_[2];
            px[v] = kx - sx_ * kz;
            py[v] = ky - sy_ * kz;
        }
        const float u = px[2] * py[1] - py[2] * px[1], v = px[0] * py[2] - py[0] * px[2];
        const float e = px[1] * py[0] - py[1] * px[0];
        const bool any_zero = u == 0.0f || v == 0.0f || e == 0.0f;
        const bool any_neg = u < 0.0f || v < 0.0f || e < 0.0f, any_pos = u > 0.0f || v > 0.0f || e > 0.0f;
        return !(!any_zero && any_neg && any_pos);
    }
    bool sphere_lane(const PrimBlock& block, std::uint32_t i) const {
        float f[3], l[3];
        for (int k = 0; k < 3; ++k) f[k] = org_[k] - block.row[k][i];
        const float b = -((f[0] * dir_[0] + f[1] * dir_[1]) + f[2] * dir_[2]);
        const float s = b / dir_dot_;
        for (int k = 0; k < 3; ++k) l[k] = f[k] + dir_[k] * s;
        const float radius = block.row[3][i];
        const float disc = dir_dot_ * (radius * radius - ((l[0] * l[0] + l[1] * l[1]) + l[2] * l[2]));
        return disc >= 0.0f;
    }

    std::uint64_t triangle_count_;
    int k_[3];
    float org_k_[3], sx_, sy_, org_[3], dir_[3], dir_dot_;
};

#if !defined(__AVX2__)
using CandidateFilter = PortableFilter;
#else
/// Per-ray constants of the pre-test.
class CandidateFilter {
public:
    CandidateFilter(const Scene& scene, const PreparedRay& pr) {
        const WatertightRay& w = pr.watertight;
        triangle_count_ = scene.triangle_count();
        kx_ = w.kx;
        ky_ = w.ky;
        kz_ = w.kz;
        const float org[3] = {w.org.x, w.org.y, w.org.z};
        org_k_[0] = _mm256_set1_ps(org[w.kx]);
        org_k_[1] = _mm256_set1_ps(org[w.ky]);
        org_k_[2] = _mm256_set1_ps(org[w.kz]);
        sx_ = _mm256_set1_ps(w.sx);
        sy_ = _mm256_set1_ps(w.sy);
        const Ray& r = pr.frame;  // the origin the scalar tests compute from (primitive.h)
        for (int k = 0; k < 3; ++k) {
            org_[k] = _mm256_set1_ps(r.org[k]);
            dir_[k] = _mm256_set1_ps(r.dir[k]);
        }
        dir_dot_ = _mm256_set1_ps(dot(r.dir, r.dir));  // a of sphere.h, the same float
    }

    /// Of the lanes in `lanes` (bit i: slot i of the block), those whose primitive may be hit:
    /// the scalar test must decide them. kNoHit lanes are dropped.
    std::uint32_t maybe_hit(const PrimBlock& block, std::uint32_t lanes) const {
        const __m256i id = _mm256_load_si256(reinterpret_cast<const __m256i*>(block.id));
        const __m256i none = _mm256_cmpeq_epi32(id, _mm256_set1_epi32(-1));
        lanes &= ~std::uint32_t(_mm256_movemask_ps(_mm256_castsi256_ps(none)));
        // Triangles come first in the id space; ids stay far below 2^31 (32-bit slots).
        const __m256i is_tri = _mm256_cmpgt_epi32(_mm256_set1_epi32(std::int32_t(triangle_count_)), id);
        const std::uint32_t tri_lanes = std::uint32_t(_mm256_movemask_ps(_mm256_castsi256_ps(is_tri))) & lanes;
        std::uint32_t keep = 0;
        if (tri_lanes) keep |= triangle_lanes(block) & tri_lanes;
        if (tri_lanes != lanes) keep |= sphere_lanes(block) & lanes & ~tri_lanes;
        return keep;
    }

private:
    /// Lanes the watertight test does not reject at its edge-sign test (triangle.h).
    std::uint32_t triangle_lanes(const PrimBlock& block) const {
        // p[v] = vertex v - origin, in the ray's permuted axes: a[kx], a[ky], a[kz] of triangle.h.
        auto coord = [&](int vertex, int axis, __m256 org) {
            return _mm256_sub_ps(_mm256_load_ps(block.row[3 * vertex + axis]), org);
        };
        __m256 px[3], py[3];
        for (int v = 0; v < 3; ++v) {
            const __m256 kx = coord(v, kx_, org_k_[0]), ky = coord(v, ky_, org_k_[1]), kz = coord(v, kz_, org_k_[2]);
            px[v] = _mm256_sub_ps(kx, _mm256_mul_ps(sx_, kz));
            py[v] = _mm256_sub_ps(ky, _mm256_mul_ps(sy_, kz));
        }
        // u = cx*by - cy*bx, v = ax*cy - ay*cx, e = bx*ay - by*ax
        const __m256 u = _mm256_sub_ps(_mm256_mul_ps(px[2], py[1]), _mm256_mul_ps(py[2], px[1]));
        const __m256 v = _mm256_sub_ps(_mm256_mul_ps(px[0], py[2]), _mm256_mul_ps(py[0], px[2]));
        const __m256 e = _mm256_sub_ps(_mm256_mul_ps(px[1], py[0]), _mm256_mul_ps(py[1], px[0]));
        const __m256 zero = _mm256_setzero_ps();
        const __m256 any_zero = _mm256_or_ps(_mm256_or_ps(_mm256_cmp_ps(u, zero, _CMP_EQ_OQ), _mm256_cmp_ps(v, zero, _CMP_EQ_OQ)),
                                             _mm256_cmp_ps(e, zero, _CMP_EQ_OQ));
        const __m256 any_neg = _mm256_or_ps(_mm256_or_ps(_mm256_cmp_ps(u, zero, _CMP_LT_OQ), _mm256_cmp_ps(v, zero, _CMP_LT_OQ)),
                                            _mm256_cmp_ps(e, zero, _CMP_LT_OQ));
        const __m256 any_pos = _mm256_or_ps(_mm256_or_ps(_mm256_cmp_ps(u, zero, _CMP_GT_OQ), _mm256_cmp_ps(v, zero, _CMP_GT_OQ)),
                                            _mm256_cmp_ps(e, zero, _CMP_GT_OQ));
        // Rejected: no zero (the double re-evaluation would run) and mixed signs.
        const __m256 rejected = _mm256_andnot_ps(any_zero, _mm256_and_ps(any_neg, any_pos));
        return ~std::uint32_t(_mm256_movemask_ps(rejected)) & 0xffu;
    }

    /// Lanes whose discriminant is >= 0 (sphere.h).
    std::uint32_t sphere_lanes(const PrimBlock& block) const {
        __m256 f[3];
        for (int k = 0; k < 3; ++k) f[k] = _mm256_sub_ps(org_[k], _mm256_load_ps(block.row[k]));
        const __m256 radius = _mm256_load_ps(block.row[3]);
        auto dot3 = [](const __m256* p, const __m256* q) {
            return _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(p[0], q[0]), _mm256_mul_ps(p[1], q[1])), _mm256_mul_ps(p[2], q[2]));
        };
        const __m256 sign = _mm256_set1_ps(-0.0f);
        const __m256 b = _mm256_xor_ps(dot3(f, dir_), sign);  // -dot(f, dir)
        const __m256 s = _mm256_div_ps(b, dir_dot_);
        __m256 l[3];
        for (int k = 0; k < 3; ++k) l[k] = _mm256_add_ps(f[k], _mm256_mul_ps(dir_[k], s));
        const __m256 disc = _mm256_mul_ps(dir_dot_, _mm256_sub_ps(_mm256_mul_ps(radius, radius), dot3(l, l)));
        return std::uint32_t(_mm256_movemask_ps(_mm256_cmp_ps(disc, _mm256_setzero_ps(), _CMP_GE_OQ)));
    }

    std::uint32_t triangle_count_ = 0;
    int kx_ = 0, ky_ = 1, kz_ = 2;
    __m256 org_k_[3], sx_, sy_;
    __m256 org_[3], dir_[3], dir_dot_;
};
#endif

/// What first_possible_hit tells the counting pass: a block was pre-tested, and with how
/// many lanes kept. The timed pass passes NoBlockTally, which the compiler removes.
struct NoBlockTally {
    void block(const PrimBlock& /*b*/, std::uint32_t /*kept*/) {}
};

/// Calls test(block, lane) for the slots [first, first + count) of a leaf that the pre-test
/// cannot reject, in slot order, until it returns true; returns the slot where it did, or
/// first + count. Slots holding kNoHit are skipped.
template <class Test, class Tally = NoBlockTally>
std::uint64_t first_possible_hit(const CandidateFilter& filter, const LeafData& leaf, std::uint64_t first,
                                 std::uint64_t count, Test&& test, Tally&& tally = {}) {
    const std::uint64_t end = first + count;
    for (std::uint64_t slot = first; slot < end;) {
        const std::uint64_t block = slot / kBlockLanes, lane0 = slot % kBlockLanes;
        const std::uint64_t lanes = std::min<std::uint64_t>(kBlockLanes - lane0, end - slot);
        const std::uint32_t mask = ((1u << lanes) - 1u) << lane0;
        const PrimBlock& b = leaf.blocks[block];
        std::uint32_t keep = filter.maybe_hit(b, mask);
        tally.block(b, keep);
        for (; keep != 0; keep &= keep - 1) {
            const std::uint32_t k = std::uint32_t(std::countr_zero(keep));
            if (test(b, k)) return block * kBlockLanes + k;
        }
        slot += lanes;
    }
    return end;
}

}  // namespace lsb
