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

}  // namespace lsb
