#include "linespace/mask_atlas.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <stdexcept>

#include "linespace/ntree_node.h"
#include "linespace/shaft.h"

namespace lsb {
namespace {

/// A closed interval of lambda, the weight of patch A; empty when lo > hi. The bounds are
/// quotients beta / alpha of integers below 2^10 in magnitude (scaled atlas coordinates), held
/// as doubles: equal quotients round to the same double, and two different ones differ by more
/// than 2^-20, far above the 2^-53 relative rounding of one division, so every comparison
/// below is the exact comparison of the fractions.
struct LambdaRange {
    double lo = 0.0, hi = 1.0;

    bool empty() const { return lo > hi; }
    /// Adds the constraint alpha * lambda <= beta.
    void require(std::int32_t alpha, std::int32_t beta) {
        if (alpha > 0) {
            hi = std::min(hi, double(beta) / double(alpha));
        } else if (alpha < 0) {
            lo = std::max(lo, double(beta) / double(alpha));
        } else if (beta < 0) {
            lo = 1.0;
            hi = 0.0;
        }
    }
    LambdaRange intersect(const LambdaRange& o) const { return {std::max(lo, o.lo), std::min(hi, o.hi)}; }
};

/// An axis-aligned box in scaled atlas coordinates.
struct IntBox {
    std::array<std::int32_t, 3> lo, hi;
};

/// First fine patch (of N per face side) of coarse patch k of M: the smallest u with
/// floor(u M / N) = k.
std::int32_t coarse_begin(int n, int m, int k) { return (k * n + m - 1) / m; }

/// Patch `patch` of the M x M patch grid in scaled atlas coordinates: the union of its fine
/// patches (M = N: one fine patch).
IntBox patch_box(int n, int m, std::uint32_t patch) {
    const PatchCoord p = patch_coord(m, patch);
    const int a = face_axis(p.face), b = (a + 1) % 3, c = (a + 2) % 3;
    IntBox box;
    box.lo[a] = box.hi[a] = face_side(p.face) * n * kAtlasScale;
    box.lo[b] = coarse_begin(n, m, p.u) * kAtlasScale;
    box.hi[b] = coarse_begin(n, m, p.u + 1) * kAtlasScale;
    box.lo[c] = coarse_begin(n, m, p.v) * kAtlasScale;
    box.hi[c] = coarse_begin(n, m, p.v + 1) * kAtlasScale;
    return box;
}

/// The lambdas for which lambda*A + (1-lambda)*B meets [cell_lo, cell_hi] on one axis.
LambdaRange axis_range(const IntBox& a, const IntBox& b, int axis, std::int32_t cell_lo, std::int32_t cell_hi) {
    LambdaRange r;
    r.require(a.lo[axis] - b.lo[axis], cell_hi - b.lo[axis]);  // lower end of the box <= cell_hi
    r.require(b.hi[axis] - a.hi[axis], b.hi[axis] - cell_lo);  // upper end of the box >= cell_lo
    return r;
}

/// Per axis and child index, the lambda range of one shaft.
struct ShaftRanges {
    std::array<std::array<LambdaRange, kNTreeMaxN>, 3> axis;

    ShaftRanges(int n, int m, std::uint32_t patch_a, std::uint32_t patch_b, int margin) {
        const IntBox a = patch_box(n, m, patch_a), b = patch_box(n, m, patch_b);
        for (int ax = 0; ax < 3; ++ax)
            for (int i = 0; i < n; ++i)
                axis[ax][i] = axis_range(a, b, ax, i * kAtlasScale - margin, (i + 1) * kAtlasScale + margin);
    }
};

/// Calls touched(cell) for every child cell the shaft's hull touches. The cells touched along
/// one axis, for fixed indices on the slower axes, are contiguous (they meet one interval:
/// the hull's extent there), so each scan stops at the first miss after a hit.
template <class Touched>
void for_each_touched_cell(int n, const ShaftRanges& r, Touched touched) {
    for (int z = 0; z < n; ++z) {
        const LambdaRange& rz = r.axis[2][z];
        if (rz.empty()) continue;
        bool any_y = false;
        for (int y = 0; y < n; ++y) {
            const LambdaRange ryz = rz.intersect(r.axis[1][y]);
            if (ryz.empty()) {
                if (any_y) break;
                continue;
            }
            any_y = true;
            bool any_x = false;
            for (int x = 0; x < n; ++x) {
                if (ryz.intersect(r.axis[0][x]).empty()) {
                    if (any_x) break;
                    continue;
                }
                any_x = true;
                touched(cell_index(n, x, y, z));
            }
        }
    }
}

}  // namespace

bool shaft_touches_cell(int n, std::uint32_t patch_a, std::uint32_t patch_b, int x, int y, int z, int margin) {
    return shaft_touches_cell(n, n, patch_a, patch_b, x, y, z, margin);
}

bool shaft_touches_cell(int n, int m, std::uint32_t patch_a, std::uint32_t patch_b, int x, int y, int z, int margin) {
    const IntBox a = patch_box(n, m, patch_a), b = patch_box(n, m, patch_b);
    const int c[3] = {x, y, z};
    LambdaRange r;
    for (int ax = 0; ax < 3; ++ax)
        r = r.intersect(axis_range(a, b, ax, c[ax] * kAtlasScale - margin, (c[ax] + 1) * kAtlasScale + margin));
    return !r.empty();
}

std::uint64_t MaskAtlas::bytes_for(int n) {
    return std::uint64_t(n) * n * n * shaft_words(n) * sizeof(std::uint64_t);
}

MaskAtlas::MaskAtlas(int n, int margin) : n_(n), words_(shaft_words(n)) {
    const std::uint32_t cells = std::uint32_t(n) * n * n, shafts = shaft_count(n);
    bits_.assign(std::size_t(cells) * words_, 0);
    // One task per 8 words (512 shafts): every task writes its own cache line of each mask.
    const std::uint32_t groups = (shafts + 511) / 512;
    tbb::parallel_for(std::uint32_t(0), groups, [&](std::uint32_t g) {
        const std::uint32_t end = std::min(shafts, (g + 1) * 512);
        for (std::uint32_t s = g * 512; s < end; ++s) {
            const auto [pa, pb] = shaft_patches(n, s);
            const ShaftRanges ranges(n, n, pa, pb, margin);
            for_each_touched_cell(n, ranges, [&](std::uint32_t cell) {
                bits_[std::size_t(cell) * words_ + (s >> 6)] |= std::uint64_t(1) << (s & 63u);
            });
        }
    });
}

bool MaskAtlas::touches(std::uint32_t shaft, std::uint32_t cell) const { return shaft_bit(mask(cell), shaft); }

std::uint64_t ShaftRows::bytes_for(int n, int m) {
    return std::uint64_t(shaft_count(m)) * cell_words(n) * sizeof(std::uint64_t);
}

ShaftRows::ShaftRows(int n, int m, int margin) : n_(n), m_(m), words_(cell_words(n)) {
    if (m < 1 || m > n) throw std::invalid_argument("ShaftRows: patch resolution outside 1..N");
    const std::uint32_t shafts = shaft_count(m);
    bits_.assign(std::size_t(shafts) * words_, 0);
    tbb::parallel_for(tbb::blocked_range<std::uint32_t>(0, shafts, 256), [&](const tbb::blocked_range<std::uint32_t>& r) {
        for (std::uint32_t s = r.begin(); s != r.end(); ++s) {
            const auto [pa, pb] = shaft_patches(m, s);
            const ShaftRanges ranges(n, m, pa, pb, margin);
            std::uint64_t* out = bits_.data() + std::size_t(s) * words_;
            for_each_touched_cell(n, ranges, [&](std::uint32_t cell) { out[cell >> 6] |= std::uint64_t(1) << (cell & 63u); });
        }
    });
}

}  // namespace lsb
