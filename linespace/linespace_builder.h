#pragma once
/// Set-up of the line spaces (paper, section 3.3, Algorithm 2). The line space of an inner node
/// is the OR of the atlas masks of its non-empty children; with the atlas stored by shaft
/// (mask_atlas.h) that OR is (occupancy AND cells(shaft)) != 0, evaluated at lookup time, so no
/// node stores line-space bits: the set-up builds the one table every node shares. The table
/// also gives the cells ahead of a ray's current cell, which lets the traversal ask the line
/// space about the rest of a walk and not only about a whole node (ntree_traversal.h).
#include <array>
#include <cstdint>
#include <vector>

#include "linespace/mask_atlas.h"
#include "linespace/ntree_node.h"
#include "linespace/shaft.h"

namespace lsb {

/// The line-space table can cost at most this share of the tree's bytes: the patch resolution
/// M is the largest (up to N) whose atlas fits, at least 2.
inline constexpr double kLineSpaceShare = 0.1;

struct LineSpaceTable {
    int n = 0;
    int m = 0;                           ///< patches per face side
    std::uint32_t words = 0;             ///< cell_words(n): words of an atlas row and of an occupancy set
    MaskAtlas atlas;                     ///< rows of the 15 M^4 shafts
    std::vector<std::uint8_t> coarse;    ///< fine patch coordinate u in [0, N) -> coarse floor(u M / N)
    /// ahead[(2 * axis + side) * N + i]: the cells whose coordinate along `axis` is >= i (side 0,
    /// a ray going up) or <= i (side 1, going down); `words` words each.
    std::vector<std::uint64_t> ahead;
    /// Per depth, the largest ray scale (|origin| + |root box coordinates|, max norm) whose
    /// float entry and exit points are provably within the atlas's cell margin; rays of a
    /// larger scale do not look up line spaces at that depth (see ntree_traversal.h).
    std::array<float, kNTreeMaxDepth + 1> max_ray_scale{};

    const std::uint64_t* ahead_of(int axis, int side, int i) const {
        return ahead.data() + (std::size_t(2 * axis + side) * std::size_t(n) + std::size_t(i)) * words;
    }
    std::uint64_t bytes() const {
        return atlas.bytes() + coarse.capacity() + ahead.capacity() * sizeof(std::uint64_t);
    }
};

/// The largest patch resolution M in [2, N] whose atlas costs at most kLineSpaceShare of
/// `tree_bytes` (2 when none does).
int line_space_resolution(int n, std::uint64_t tree_bytes);

LineSpaceTable build_line_space_table(const NTree& tree, int m);

/// Relative float error bound (in units of the ray scale) that the traversal assumes for its
/// entry, exit and cell points: 32 units in the last place, about three times what the slab
/// test, the point evaluation and the shared intersectors can accumulate.
inline constexpr float kPointErrorBound = 32.0f / 16777216.0f;

}  // namespace lsb
