#pragma once
/// `sparse:F`, a generated scene whose emptiness is its one knob (issue 19, item 5): clusters of
/// small triangles in a fraction F of the 16^3 blocks of the unit box, the same count at every F.
#include <array>
#include <cstdint>

#include "core/camera.h"
#include "core/scene.h"

namespace lsb {

/// Blocks per axis of the unit box; a block is 1/16 on a side.
inline constexpr int kSparseBlocksPerAxis = 16;
inline constexpr std::uint32_t kSparseBlockCount = 16 * 16 * 16;
/// Triangles spread over the chosen blocks, whatever the fill.
inline constexpr std::uint32_t kSparseClusterTriangles = 65536;
/// The seed `sparse:F` is generated from (HARNESS.md, "Scenes").
inline constexpr std::uint32_t kSparseSceneSeed = 1;

/// Blocks that hold triangles at `fill` in (0, 1]: round(fill * 4096), at least 1.
std::uint32_t sparse_block_count(double fill);

/// The scene of `sparse:F`: sparse_block_count(fill) blocks chosen from `seed` (the chosen
/// blocks of a smaller fill are among those of a larger one), kSparseClusterTriangles
/// equilateral triangles of edge about 1/3 of a block, randomly oriented, spread as evenly as
/// integer division allows over them (ids block by block, blocks in order x, then y, then z),
/// then two tiny triangles touching the corners (0,0,0) and (1,1,1), so that the bounds, and so
/// every structure's root box, are the unit box at every fill. All arithmetic is on integers
/// (a 2^20 lattice, exact in float), so every platform and compiler generates the same bits.
/// With three views and three lights; not finalized. Throws std::invalid_argument for a fill
/// outside (0, 1].
Scene make_sparse_scene(double fill, std::uint32_t seed);

/// Three 45-degree views from outside the unit box at its centre, up +Z, the whole box in each.
std::array<Camera, 3> sparse_scene_views();

/// Three point lights above the unit box, on three sides.
std::array<Vec3, 3> sparse_scene_lights();

}  // namespace lsb
