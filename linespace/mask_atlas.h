#pragma once
/// The mask atlas (paper, section 3.3): for each of the N^3 child positions of a node, the
/// set of shafts whose hull touches that child cell. It depends on N only, is computed once
/// per structure in parallel (oneTBB) and reused by the set-up of every node (Algorithm 2).
///
/// Exact: "the hull of two patches touches a cell" is a one-variable linear program, solved
/// in scaled integer coordinates (DESIGN.md, "The mask atlas"). Cells are enlarged by
/// kAtlasCellMargin / kAtlasScale of a cell so that lookups with float-rounded entry and exit
/// points stay conservative.
#include <cstdint>
#include <vector>

namespace lsb {

inline constexpr int kAtlasScale = 16;
inline constexpr int kAtlasCellMargin = 1;

/// Exact: does the hull of the two closed patches (on different faces) touch the closed child
/// cell (x, y, z) enlarged by `margin` / kAtlasScale of a cell on every side?
bool shaft_touches_cell(int n, std::uint32_t patch_a, std::uint32_t patch_b, int x, int y, int z,
                        int margin = kAtlasCellMargin);
/// The same for patches of the coarser M x M patch grid (M <= N) of each face: coarse patch U
/// is the union of the fine patches u with floor(u M / N) = U.
bool shaft_touches_cell(int n, int m, std::uint32_t patch_a, std::uint32_t patch_b, int x, int y, int z,
                        int margin = kAtlasCellMargin);

/// 64-bit words of a set of child cells of a node (one bit per cell, cell_index order).
constexpr std::uint32_t cell_words(int n) { return (std::uint32_t(n) * std::uint32_t(n) * std::uint32_t(n) + 63u) / 64u; }

class MaskAtlas {
public:
    MaskAtlas() = default;
    /// Computes the N^3 masks, parallel over groups of 512 shafts (whole cache lines).
    explicit MaskAtlas(int n, int margin = kAtlasCellMargin);

    /// Bytes the atlas of N holds: N^3 masks of shaft_words(N) words, about 15 N^7 bits
    /// (N = 10: 18.75 MB; N = 16: 503 MB, i.e. 4 Gbit). Every N is computed in full; the
    /// build's memory budget is what refuses a large one.
    static std::uint64_t bytes_for(int n);

    int n() const { return n_; }
    std::uint32_t words_per_mask() const { return words_; }
    /// Mask of child cell `cell` (cell_index order): shaft_words(N) words.
    const std::uint64_t* mask(std::uint32_t cell) const { return bits_.data() + std::size_t(cell) * words_; }
    bool touches(std::uint32_t shaft, std::uint32_t cell) const;
    std::uint64_t bytes() const { return bits_.capacity() * sizeof(std::uint64_t); }

private:
    int n_ = 0;
    std::uint32_t words_ = 0;
    std::vector<std::uint64_t> bits_;
};

/// The atlas stored by shaft instead of by cell, at a patch resolution M <= N: for each of the
/// 15 M^4 shafts, the set of child cells its hull touches (DESIGN.md, "The shaft table").
/// A node's line-space bit for a shaft is then (occupancy AND row) != 0, Algorithm 2's OR
/// evaluated at lookup time.
class ShaftRows {
public:
    ShaftRows() = default;
    ShaftRows(int n, int m, int margin = kAtlasCellMargin);

    /// 15 M^4 rows of cell_words(N) words (N = M = 10: 18.3 MiB; N = 10, M = 5: 1.1 MiB).
    static std::uint64_t bytes_for(int n, int m);

    int n() const { return n_; }
    int m() const { return m_; }
    std::uint32_t words_per_row() const { return words_; }
    /// The cells shaft `shaft` (shaft_index of the M grid) touches.
    const std::uint64_t* row(std::uint32_t shaft) const { return bits_.data() + std::size_t(shaft) * words_; }
    bool touches(std::uint32_t shaft, std::uint32_t cell) const { return (row(shaft)[cell >> 6] >> (cell & 63u)) & 1u; }
    std::uint64_t bytes() const { return bits_.capacity() * sizeof(std::uint64_t); }

private:
    int n_ = 0, m_ = 0;
    std::uint32_t words_ = 0;
    std::vector<std::uint64_t> bits_;
};

}  // namespace lsb
