#pragma once
/// The line space as one table shared by every node (`linespace:mode=table`): the atlas stored
/// by shaft at a patch resolution M <= N (mask_atlas.h, ShaftRows), so that a node's
/// line-space bit is (occupancy AND row(shaft)) != 0, evaluated at lookup, and no node stores
/// bits. The table also holds, per axis and direction, the cells "ahead" of a cell, which lets
/// the traversal ask about the rest of a walk through a node, not only about the whole node:
/// after a ray leaves a non-empty cell (DESIGN.md, "The shaft table").
#include <array>
#include <cstdint>
#include <vector>

#include "linespace/mask_atlas.h"
#include "linespace/ntree_node.h"

namespace lsb {

/// The table may cost at most this share of the tree's bytes when M is chosen automatically.
inline constexpr double kShaftTableShare = 0.1;

struct ShaftTable {
    int n = 0;
    int m = 0;                          ///< patches per face side
    ShaftRows rows;                     ///< the cells of each of the 15 M^4 shafts
    std::vector<std::uint8_t> coarse;   ///< fine patch coordinate u in [0, N) -> floor(u M / N)
    /// ahead[(2 * axis + side) * N + i]: the cells whose coordinate along `axis` is >= i
    /// (side 0, a ray going up or parallel) or <= i (side 1, going down); cell_words(N) each.
    std::vector<std::uint64_t> ahead;
    /// Per depth, the largest ray scale whose lookups are trusted (as LineSpaces::max_ray_scale).
    std::array<float, kNTreeMaxDepth + 1> max_ray_scale{};

    const std::uint64_t* ahead_of(int axis, int side, int i) const {
        return ahead.data() + (std::size_t(2 * axis + side) * std::size_t(n) + std::size_t(i)) * rows.words_per_row();
    }
    std::uint64_t bytes() const { return rows.bytes() + coarse.capacity() + ahead.capacity() * sizeof(std::uint64_t); }
};

/// The largest M in [2, N] whose table costs at most kShaftTableShare of `tree_bytes` (2 when
/// none does; N < 2 cannot occur).
int shaft_table_resolution(int n, std::uint64_t tree_bytes);

/// Bytes the table of (N, M) will hold.
std::uint64_t shaft_table_bytes(int n, int m);

ShaftTable build_shaft_table(const NTree& tree, int m);

}  // namespace lsb
