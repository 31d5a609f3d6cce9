#include "baselines/grid_traversal.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/leaf_loop.h"

namespace lsb {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

/// The 3D-DDA of Amanatides & Woo (1987): the cells pierced by the ray's segment inside the
/// grid, in order, each with the t at which the ray leaves it. The segment is first clipped
/// to the domain, so rays starting inside or on the boundary, and tnear/tfar, need no special
/// case. Each plane crossing is computed from the plane itself, not accumulated, so the
/// error stays a few ulps (far below the binning margin) however long the walk.
/// Returns the number of cells entered (when kCount); the counting pass adds the walk's parts to `sum`.
template <bool kCount, class Visit>
std::uint64_t walk_cells(const UniformGrid& g, const Ray& r, Visit& visit, TraceCounters& sum) {
    const Vec3 inv{1.0f / r.dir.x, 1.0f / r.dir.y, 1.0f / r.dir.z};
    float t_enter, t_leave;
    if (!clip_to_box(g.domain, r.org, inv, r.tnear, r.tfar, t_enter, t_leave)) return 0;

    const Vec3 start = r.org + r.dir * t_enter;
    int cell[3], step[3], out[3];
    float t_next[3];
    for (int a = 0; a < 3; ++a) {
        const float u = (start[a] - g.domain.lo[a]) * g.inv_cell_size[a];
        cell[a] = std::clamp(int(std::floor(std::clamp(u, -1.0f, float(g.res[a])))), 0, g.res[a] - 1);
        if (!std::isfinite(inv[a])) {  // parallel to the axis' planes: never crosses one
            step[a] = 0;
            out[a] = -2;
            t_next[a] = kInf;
        } else if (r.dir[a] > 0.0f) {
            step[a] = 1;
            out[a] = g.res[a];
            t_next[a] = (g.plane(a, cell[a] + 1) - r.org[a]) * inv[a];
        } else {
            step[a] = -1;
            out[a] = -1;
            t_next[a] = (g.plane(a, cell[a]) - r.org[a]) * inv[a];
        }
    }

    // The walk's state in scalars (registers); each step computes the next cell and its far
    // crossing along all three axes while the axis is chosen, then selects (a short
    // dependency chain); the same float expression per axis as a step along that axis alone.
    int cx = cell[0], cy = cell[1], cz = cell[2];
    float nx = t_next[0], ny = t_next[1], nz = t_next[2];
    const int far[3] = {step[0] > 0 ? 1 : 0, step[1] > 0 ? 1 : 0, step[2] > 0 ? 1 : 0};
    std::uint64_t visits = 0;
    WalkTally tally;  // counting pass: the grid is one walk
    if constexpr (kCount) sum.enter_node(0);
    for (;;) {
        const float t_exit = std::min(std::min(nx, ny), std::min(nz, t_leave));
        const std::uint32_t c = g.cell_index(cx, cy, cz);
        const std::uint32_t count = g.cell_begin[c + 1] - g.cell_begin[c];
        if constexpr (kCount) ++visits, tally.step(count != 0), visit.touch(&g.cell_begin[c], 2 * sizeof g.cell_begin[c]);
        if (visit(g.cell_begin[c], count, t_exit)) return visits;
        if (t_exit >= t_leave) break;
        const int x = cx + step[0], y = cy + step[1], z = cz + step[2];
        const float after_x = (g.plane(0, x + far[0]) - r.org[0]) * inv[0];
        const float after_y = (g.plane(1, y + far[1]) - r.org[1]) * inv[1];
        const float after_z = (g.plane(2, z + far[2]) - r.org[2]) * inv[2];
        const bool x_before_y = nx < ny;
        const bool ax = x_before_y & (nx < nz), ay = !x_before_y & (ny < nz), az = !ax & !ay;
        if ((ax & (x == out[0])) | (ay & (y == out[1])) | (az & (z == out[2]))) break;
        cx = ax ? x : cx;
        cy = ay ? y : cy;
        cz = az ? z : cz;
        nx = ax ? after_x : nx;
        ny = ay ? after_y : ny;
        nz = az ? after_z : nz;
    }
    if constexpr (kCount) tally.end(sum);
    return visits;
}

/// The walk of the shared per-ray loop (core/leaf_loop.h).
template <class Leaves>
void walk(const UniformGrid& grid, const Ray& r, Leaves& leaves, TraceCounters& sum) {
    if (grid.is_empty()) return;
    const std::uint64_t visits = walk_cells<Leaves::kCounting>(grid, r, leaves, sum);
    if constexpr (Leaves::kCounting) sum.node_visits += visits;
}

}  // namespace

void grid_intersect(const UniformGrid& grid, const Scene& scene, std::span<const Ray> rays, std::span<Hit> hits,
                    TraceCounters* counters) {
    trace_closest_hits(scene, grid.leaf_data(), rays, hits, counters,
                       [&](const PreparedRay& pr, auto& leaves, TraceCounters& sum) { walk(grid, pr.ray, leaves, sum); });
}

void grid_occluded(const UniformGrid& grid, const Scene& scene, std::span<const Ray> rays,
                   std::span<std::uint8_t> occluded, TraceCounters* counters) {
    trace_any_hits(scene, grid.leaf_data(), rays, occluded, counters,
                   [&](const PreparedRay& pr, auto& leaves, TraceCounters& sum) { walk(grid, pr.ray, leaves, sum); });
}

}  // namespace lsb
