#pragma once
/// Builds a UniformGrid over a scene: exact, conservative binning in parallel (oneTBB).
#include <cstdint>

#include "baselines/grid.h"
#include "core/accel.h"
#include "core/scene.h"

namespace lsb {

/// Density of the automatic resolution, in cells per primitive. A grid is fastest with O(N)
/// cells for N well-behaved primitives (Cleary & Wyvill 1988; Ize, Shirley & Parker 2007).
inline constexpr double kAutoCellsPerPrim = 8.0;

/// res = 0: R = clamp(round(cbrt(kAutoCellsPerPrim * N)), 1, 512) = about 2 cbrt(N).
int auto_grid_resolution(std::uint32_t prim_count);

/// Cells per axis for a requested resolution R: R, except that an axis gets at most one cell
/// per 8 binning margins of extent (a flat axis gets one cell instead of R identical ones).
void grid_axis_resolution(const Aabb& scene_bounds, int res, int out[3]);

/// Bytes of the cell offsets of such a grid plus one id per primitive: the lower bound the
/// memory budget is checked against before anything is allocated.
std::uint64_t estimate_grid_bytes(const Scene& scene, int res);

/// R x R x R cells over the scene bounds (res 1..512). Throws InputError when the grid would
/// exceed options.memory_budget_bytes (when non-zero) or 2^32 - 1 primitive references.
UniformGrid build_uniform_grid(const Scene& scene, int res, const BuildOptions& options);

}  // namespace lsb
