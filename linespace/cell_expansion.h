#pragma once
/// Cell expansion (`expand=1`), the grid literature's empty-space skip (Perard-Gayot,
/// Kalojanov and Slusallek, "GPU Ray Tracing using Irregular Grids", 2017): every empty child
/// cell of an inner node stores an all-empty box of cells around it, and a walk that steps into
/// the cell goes straight to the box's exit instead of stepping its cells one by one. The jump
/// lands on the cell, t and crossings the step loop would reach, bit for bit (DESIGN.md,
/// "Cell expansion"), so hits do not change; only the cells stepped do.
#include <cstdint>
#include <vector>

#include "linespace/ntree_node.h"

namespace lsb {

/// The box of an empty cell as six 4-bit extents, in cells beyond the cell: bits 8a..8a+3 toward
/// lower coordinates of axis a, bits 8a+4..8a+7 toward higher ones (N <= 16: an extent <= 15).
/// 0 for an occupied cell and for an empty cell with no empty neighbour to grow into.
using ExpansionWord = std::uint32_t;

/// The bit offset of the extent along axis a toward the ray's direction (step +1 or -1).
constexpr int expansion_shift(int axis, int step) { return 8 * axis + (step > 0 ? 4 : 0); }

struct CellExpansion {
    std::uint32_t cells_per_node = 0;
    std::vector<ExpansionWord> words;  ///< cells_per_node per inner node, in cell order

    const ExpansionWord* of(std::uint32_t node) const { return words.data() + std::size_t(node) * cells_per_node; }
    std::uint64_t bytes() const { return words.capacity() * sizeof(ExpansionWord); }
};

/// Bytes the expansion of a tree with `inner_nodes` nodes of N^3 children holds.
std::uint64_t cell_expansion_bytes(int n, std::uint64_t inner_nodes);

/// Per empty cell, the box grown from the cell one face at a time, in turn (-x, +x, -y, +y,
/// -z, +z), while the slab it adds is empty and inside the node.
CellExpansion build_cell_expansion(const NTree& tree);

}  // namespace lsb
