#include "baselines/grid_builder.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <stdexcept>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <string>

#include "core/budget.h"
#include "core/error.h"
#include "core/overlap.h"

namespace lsb {
namespace {

/// A slot of a cell: its id and its share of the leaf block (core/leaf_blocks.h).
constexpr std::uint64_t kBytesPerSlot = sizeof(std::uint32_t) + sizeof(PrimBlock) / kBlockLanes;

struct CellRange {
    int lo[3], hi[3];  // inclusive
};

/// Candidate cells of a primitive: the cells its bounds touch when enlarged by twice the
/// margin. The second margin absorbs the rounding of the division (far smaller: a few ulps
/// of a cell coordinate), so no cell that the exact test would accept is left out.
CellRange candidate_cells(const UniformGrid& g, const Aabb& b) {
    CellRange r;
    for (int a = 0; a < 3; ++a) {
        const float lo = (b.lo[a] - 2.0f * g.margin - g.domain.lo[a]) * g.inv_cell_size[a];
        const float hi = (b.hi[a] + 2.0f * g.margin - g.domain.lo[a]) * g.inv_cell_size[a];
        r.lo[a] = std::clamp(int(std::floor(std::max(lo, -1.0f))), 0, g.res[a] - 1);
        r.hi[a] = std::clamp(int(std::floor(std::min(hi, float(g.res[a])))), 0, g.res[a] - 1);
    }
    return r;
}

bool contains_box(const Aabb& outer, const Aabb& inner) {
    return outer.contains(inner.lo) && outer.contains(inner.hi);
}

/// Calls fn(cell) for every cell whose box, enlarged by the margin, the primitive overlaps
/// (the exact tests of overlap.h; a triangle set up once and tested a row of cells along x
/// at a time). Degenerate triangles are never hit, so never binned.
template <class Fn>
void for_each_overlapped_cell(const UniformGrid& g, const Scene& scene, std::uint32_t prim, Fn&& fn) {
    const bool sphere = scene.is_sphere(prim);
    if (!sphere && scene.degenerate[prim]) return;
    const Aabb bounds = scene.prim_bounds(prim);
    const CellRange r = candidate_cells(g, bounds);
    if (sphere) {
        for (int z = r.lo[2]; z <= r.hi[2]; ++z)
            for (int y = r.lo[1]; y <= r.hi[1]; ++y)
                for (int x = r.lo[0]; x <= r.hi[0]; ++x) {
                    const Aabb box = enlarged(g.cell_box(x, y, z), g.margin);
                    // A primitive inside the box overlaps it; the common case for small spheres.
                    if (contains_box(box, bounds) || sphere_overlaps_box(scene.sphere(prim), box)) fn(g.cell_index(x, y, z));
                }
        return;
    }
    const TriangleBoxTester tester(scene.triangles[prim]);
    TriangleBoxTester::Row row;
    const float x_min = g.plane(0, r.lo[0]) - g.margin, x_max = g.plane(0, r.hi[0] + 1) + g.margin;
    for (int z = r.lo[2]; z <= r.hi[2]; ++z)
        for (int y = r.lo[1]; y <= r.hi[1]; ++y) {
            const Aabb first = enlarged(g.cell_box(r.lo[0], y, z), g.margin);  // the row's y and z bounds
            if (!tester.begin_row(first.lo.y, first.hi.y, first.lo.z, first.hi.z, x_min, x_max, row)) continue;
            bool hit = false;  // the overlapping cells of a row are consecutive: stop after them
            for (int x = r.lo[0]; x <= r.hi[0]; ++x) {
                if (tester.overlaps_in_row(row, g.plane(0, x) - g.margin, g.plane(0, x + 1) + g.margin)) {
                    fn(g.cell_index(x, y, z));
                    hit = true;
                } else if (hit) {
                    break;
                }
            }
        }
}

template <class Fn>
void for_each_prim_parallel(std::uint32_t prim_count, Fn&& fn) {
    tbb::parallel_for(tbb::blocked_range<std::uint32_t>(0, prim_count, 64),
                      [&](const tbb::blocked_range<std::uint32_t>& range) {
                          for (std::uint32_t p = range.begin(); p != range.end(); ++p) fn(p);
                      });
}

UniformGrid empty_layout(const Scene& scene, int res) {
    UniformGrid g;
    g.margin = binning_margin(scene.bounds);
    g.domain = enlarged(scene.bounds, g.margin);
    grid_axis_resolution(scene.bounds, res, g.res);
    const Vec3 extent = g.domain.extent();
    for (int a = 0; a < 3; ++a) {
        g.cell_size[a] = extent[a] / float(g.res[a]);
        g.inv_cell_size[a] = float(g.res[a]) / extent[a];
    }
    return g;
}

/// Count pass, offsets, fill pass (CSR). Cells are placed like leaves (core/leaf_blocks.h):
/// a cell of at most 8 ids inside one block of slots, padding (kNoHit) between cells, which a
/// cell's range [cell_begin[c], cell_begin[c + 1]) includes. The fill counts each cell's cursor
/// down from the end of its ids, which leaves it at the cell's first slot.
void bin_primitives(UniformGrid& g, const Scene& scene, int res, std::uint64_t budget) {
    const std::uint64_t cells = g.cell_count();
    g.cell_begin.assign(cells + 1, 0);
    const std::uint32_t n = scene.prim_count();
    for_each_prim_parallel(n, [&](std::uint32_t p) {
        for_each_overlapped_cell(g, scene, p, [&](std::uint32_t c) {
            std::atomic_ref<std::uint32_t>(g.cell_begin[c]).fetch_add(1, std::memory_order_relaxed);
        });
    });

    std::uint64_t total = 0;  // slots so far, padding included
    for (std::uint64_t c = 0; c < cells; ++c) {
        const std::uint32_t count = g.cell_begin[c];
        total = leaf_start(total, count) + count;
        g.cell_begin[c] = std::uint32_t(std::min<std::uint64_t>(total, std::numeric_limits<std::uint32_t>::max()));
    }
    total = (total + kBlockLanes - 1) / kBlockLanes * kBlockLanes;
    const std::string name = "grid:res=" + std::to_string(res);
    if (total > std::numeric_limits<std::uint32_t>::max())
        throw InputError(name + ": " + std::to_string(total) + " primitive slots exceed 2^32 - 1");
    const std::uint64_t bytes = (cells + 1) * sizeof(std::uint32_t) + total * kBytesPerSlot;
    if (budget != 0 && bytes > budget)
        throw over_budget(name, bytes, "cell offsets and " + std::to_string(total) + " primitive slots with their leaf blocks",
                          budget);
    g.cell_begin[cells] = std::uint32_t(total);

    g.prim_ids.assign(total, kNoHit);
    for_each_prim_parallel(n, [&](std::uint32_t p) {
        for_each_overlapped_cell(g, scene, p, [&](std::uint32_t c) {
            const std::uint32_t slot =
                std::atomic_ref<std::uint32_t>(g.cell_begin[c]).fetch_sub(1, std::memory_order_relaxed) - 1;
            g.prim_ids[slot] = p;
        });
    });

    // Ascending ids per cell (the padding, kNoHit, sorts last): a build independent of thread
    // timing, and cache-friendlier.
    tbb::parallel_for(tbb::blocked_range<std::uint64_t>(0, cells, 4096),
                      [&](const tbb::blocked_range<std::uint64_t>& range) {
                          for (std::uint64_t c = range.begin(); c != range.end(); ++c)
                              std::sort(g.prim_ids.begin() + g.cell_begin[c], g.prim_ids.begin() + g.cell_begin[c + 1]);
                      });
}

}  // namespace

int auto_grid_resolution(std::uint32_t prim_count) {
    const double r = std::round(std::cbrt(kAutoCellsPerPrim * double(prim_count)));
    return int(std::clamp(r, 1.0, double(kMaxGridRes)));
}

void grid_axis_resolution(const Aabb& scene_bounds, int res, int out[3]) {
    const float margin = binning_margin(scene_bounds);
    const Vec3 extent = scene_bounds.extent();
    for (int a = 0; a < 3; ++a) {
        const double most = std::floor(double(extent[a]) / (8.0 * double(margin)));
        out[a] = int(std::clamp(most, 1.0, double(res)));
    }
}

std::uint64_t estimate_grid_bytes(const Scene& scene, int res) {
    if (scene.bounds.is_empty()) return 0;
    int r[3];
    grid_axis_resolution(scene.bounds, res, r);
    const std::uint64_t cells = std::uint64_t(r[0]) * r[1] * r[2];
    return (cells + 1) * sizeof(std::uint32_t) + scene.prim_count() * kBytesPerSlot;
}

UniformGrid build_uniform_grid(const Scene& scene, int res, const BuildOptions& options) {
    if (res < 1 || res > kMaxGridRes) throw std::invalid_argument("build_uniform_grid: res outside 1..kMaxGridRes");
    if (scene.bounds.is_empty()) return {};  // no primitives: no cells, every ray misses
    const std::uint64_t estimate = estimate_grid_bytes(scene, res);
    if (options.memory_budget_bytes != 0 && estimate > options.memory_budget_bytes)
        throw over_budget("grid:res=" + std::to_string(res), estimate, "cell offsets and one id per primitive",
                          options.memory_budget_bytes);

    UniformGrid g = empty_layout(scene, res);
    tbb::task_arena arena(options.threads > 0 ? options.threads : tbb::task_arena::automatic);
    arena.execute([&] {
        bin_primitives(g, scene, res, options.memory_budget_bytes);
        g.leaf_blocks = LeafBlocks(scene, g.prim_ids);
    });
    return g;
}

}  // namespace lsb
