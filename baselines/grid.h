#pragma once
/// The uniform grid as plain data: res[0] x res[1] x res[2] cells over a box, the primitive
/// ids of all cells in one flat array, indexed by per-cell offsets (CSR). The builder
/// (grid_builder.cpp) fills it; the 3D-DDA (grid_traversal.cpp) reads it.
#include <cstdint>
#include <vector>

#include "core/aabb.h"
#include "core/leaf_blocks.h"

namespace lsb {

/// Largest cells per axis (the registry's range of `res`, and of the automatic choice).
inline constexpr int kMaxGridRes = 512;

struct UniformGrid {
    Aabb domain;                 ///< scene bounds enlarged by the binning margin; empty: no cells
    int res[3] = {0, 0, 0};      ///< cells per axis
    Vec3 cell_size{0.0f};
    Vec3 inv_cell_size{0.0f};
    float margin = 0.0f;         ///< binning_margin(scene bounds): cells are binned this much enlarged
    /// Cell c holds the slots prim_ids[cell_begin[c] .. cell_begin[c + 1]): its ids ascending,
    /// then kNoHit padding up to the next cell (core/leaf_blocks.h).
    std::vector<std::uint32_t> cell_begin;
    std::vector<std::uint32_t> prim_ids;
    LeafBlocks leaf_blocks;  ///< the rows of the blocks of prim_ids

    LeafData leaf_data() const { return {leaf_blocks.data()}; }

    bool is_empty() const { return cell_begin.empty(); }
    std::uint64_t cell_count() const { return std::uint64_t(res[0]) * res[1] * res[2]; }
    std::uint32_t cell_index(int x, int y, int z) const {
        return (std::uint32_t(z) * std::uint32_t(res[1]) + std::uint32_t(y)) * std::uint32_t(res[0]) +
               std::uint32_t(x);
    }

    /// Coordinate of the i-th cell plane along `axis` (i = 0 .. res). The last plane is the
    /// domain's face itself, so the DDA's exit from the last cell equals the clip's exit.
    float plane(int axis, int i) const {
        return i >= res[axis] ? domain.hi[axis] : domain.lo[axis] + float(i) * cell_size[axis];
    }

    /// The cell's box, exactly as the traversal sees it (same planes).
    Aabb cell_box(int x, int y, int z) const {
        return {{plane(0, x), plane(1, y), plane(2, z)}, {plane(0, x + 1), plane(1, y + 1), plane(2, z + 1)}};
    }
};

}  // namespace lsb
