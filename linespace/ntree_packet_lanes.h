#pragma once
/// The lanes of the packet walk (ntree_packet.h): eight rays side by side as GCC's vector
/// extensions (AVX2 where the ISA pin has it), PacketRays (a packet's rays as lanes) and the
/// few operations on lanes that packet formation, the walk and the lookup use.
///
/// This header and ntree_packet_form.h, ntree_packet_lookup.h and ntree_packet_walk.h are the
/// parts of ntree_packet.cpp, the one file that includes them: their code sits in an unnamed
/// namespace, as it did in that file, so that the compiler inlines it as it did there (a
/// template with external linkage is not inlined into its one caller as readily).
#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>
#include <limits>

#if defined(__AVX2__)
#include <immintrin.h>
#endif
#include "linespace/ntree_packet.h"

namespace lsb::ntree_packet {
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

VF vabs(VF x) { return x < 0.0f ? -x : x; }
VF max_abs(const VF* v) { return vmax(vabs(v[0]), vmax(vabs(v[1]), vabs(v[2]))); }

}  // namespace
}  // namespace lsb::ntree_packet
