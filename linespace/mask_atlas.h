#pragma once
/// The mask atlas (paper, section 3.3), stored by shaft: for each shaft, the set of child
/// cells (of the N x N x N grid of a node) that its hull touches. The atlas depends on N and
/// on the patch resolution only, is computed once per structure in parallel (oneTBB), and
/// with the node's occupancy bits it gives the node's line space: the shaft is non-empty iff
/// (occupancy AND cells(shaft)) != 0, which is Algorithm 2's OR of the masks of the non-empty
/// children, evaluated when the shaft is looked up (ntree_traversal.h).
///
/// Patch resolution: each face is split into M x M patches, M <= N; coarse patch U covers the
/// fine patches u with floor(u M / N) = U. The hull of two coarse patches is the union of the
/// hulls of their fine patch pairs (both are convex: conv(A u B) is the union of the segments
/// from A to B), so a coarse shaft touches exactly the cells some of its fine shafts touch.
///
/// Exactness: a shaft is the convex hull of its two closed patches A and B, which is the union
/// over lambda in [0, 1] of the boxes lambda*A + (1 - lambda)*B (both patches are axis-aligned
/// boxes, flat along their face's axis). Such a box meets a closed cell iff it does on each
/// axis, and on each axis that is two inequalities linear in lambda, so "hull touches cell" is
/// a one-variable linear program, solved exactly in integers: the node is [0, N]^3 in child
/// cells, scaled by kAtlasScale so that every corner is an integer. Cells are enlarged by
/// kAtlasCellMargin / kAtlasScale of a cell, which makes the rows conservative for lookups
/// whose entry and exit points are off by float rounding (see ntree_traversal.h).
#include <cstdint>
#include <vector>

#include "linespace/ntree_node.h"

namespace lsb {

inline constexpr int kAtlasScale = 16;
inline constexpr int kAtlasCellMargin = 1;

/// Exact: does the hull of the two closed patches (of the M x M patch grid, on different
/// faces) touch the closed child cell (x, y, z) of the N^3 grid, enlarged by `margin` /
/// kAtlasScale of a cell on every side?
bool shaft_touches_cell(int n, int m, std::uint32_t patch_a, std::uint32_t patch_b, int x, int y, int z,
                        int margin = kAtlasCellMargin);

class MaskAtlas {
public:
    MaskAtlas() = default;
    /// Computes the rows of the 15 M^4 shafts in parallel.
    explicit MaskAtlas(int n, int m, int margin = kAtlasCellMargin);
    explicit MaskAtlas(int n) : MaskAtlas(n, n) {}

    /// Bytes the atlas of (N, M) holds: 15 M^4 rows of cell_words(N) words (N = M = 10:
    /// 19.2 MB; N = 10, M = 5: 1.2 MB).
    static std::uint64_t bytes_for(int n, int m);

    int n() const { return n_; }
    int m() const { return m_; }
    std::uint32_t words_per_row() const { return words_; }
    /// The cells shaft `shaft` (shaft_index of the M grid) touches: words_per_row() words.
    const std::uint64_t* row(std::uint32_t shaft) const { return bits_.data() + std::size_t(shaft) * words_; }
    bool touches(std::uint32_t shaft, std::uint32_t cell) const {
        return (row(shaft)[cell >> 6] >> (cell & 63u)) & 1u;
    }
    std::uint64_t bytes() const { return bits_.capacity() * sizeof(std::uint64_t); }
    /// For fault injection in the CI gate's own tests only.
    std::vector<std::uint64_t>& mutable_bits() { return bits_; }

private:
    int n_ = 0, m_ = 0;
    std::uint32_t words_ = 0;
    std::vector<std::uint64_t> bits_;
};

}  // namespace lsb
