#pragma once
/// The arithmetic of a cell-expansion jump (linespace/ntree_traversal.cpp, Cursor::jump), kept
/// apart so that a test can hold the AVX2 form to the scalar one on every input.
#include <bit>
#include <cstdint>

#if defined(__AVX2__)
#include <immintrin.h>
#endif

namespace lsb {

/// The scalar form of crossings_before: the reference, and the code without AVX2.
inline int crossings_before_scalar(float base, float delta, int far0, int step, int ext, float t_exit, bool ties) {
    int count = 0;
    for (int k = 0; k <= ext; ++k) {
        const float t = base + float(far0 + k * step) * delta;
        count += (t < t_exit || (ties && t == t_exit)) ? 1 : 0;
    }
    return count;
}

/// How many of one axis's crossings j = 0..ext, at t = base + (far0 + j * step) * delta (the
/// walk's formula), come before an exit crossing at t_exit or are it: below it, or equal to it
/// when `ties` (the axis is the exit's or before it). The crossings do not decrease with j, so
/// these are the first ones. ext <= 15.
inline int crossings_before(float base, float delta, int far0, int step, int ext, float t_exit, bool ties) {
#if defined(__AVX2__)
    const __m256i j = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7), s = _mm256_set1_epi32(step);
    const __m256i plane_lo = _mm256_add_epi32(_mm256_set1_epi32(far0), _mm256_sign_epi32(j, s));
    const __m256 b = _mm256_set1_ps(base), d = _mm256_set1_ps(delta), te = _mm256_set1_ps(t_exit);
    const __m256 tie = _mm256_castsi256_ps(_mm256_set1_epi32(ties ? -1 : 0));
    auto before = [&](__m256i plane) {
        const __m256 t = _mm256_add_ps(b, _mm256_mul_ps(_mm256_cvtepi32_ps(plane), d));
        const __m256 lt = _mm256_cmp_ps(t, te, _CMP_LT_OQ), eq = _mm256_cmp_ps(t, te, _CMP_EQ_OQ);
        return std::uint32_t(_mm256_movemask_ps(_mm256_or_ps(lt, _mm256_and_ps(eq, tie))));
    };
    // Crossings 8..15 only for an extent above 7 (never in a node of N <= 8).
    const std::uint32_t mask =
        before(plane_lo) |
        (ext > 7 ? before(_mm256_add_epi32(plane_lo, _mm256_sign_epi32(_mm256_set1_epi32(8), s))) << 8 : 0u);
    return std::popcount(mask & ((2u << ext) - 1u));
#else
    return crossings_before_scalar(base, delta, far0, step, ext, t_exit, ties);
#endif
}

}  // namespace lsb
