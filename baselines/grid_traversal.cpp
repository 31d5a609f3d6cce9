#include "baselines/grid_traversal.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "baselines/candidate_tests.h"

namespace lsb {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

/// The 3D-DDA of Amanatides & Woo (1987): the cells pierced by the ray's segment inside the
/// grid, in order, each with the t at which the ray leaves it. The segment is first clipped
/// to the domain, so rays starting inside or on the boundary, and tnear/tfar, need no special
/// case. Each plane crossing is computed from the plane itself, not accumulated, so the
/// error stays a few ulps (far below the binning margin) however long the walk.
/// Returns the number of cells entered (when kCount).
template <bool kCount, class Visit>
std::uint64_t walk_cells(const UniformGrid& g, const Ray& r, Visit& visit) {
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

    std::uint64_t visits = 0;
    for (;;) {
        const float t_exit = std::min(std::min(t_next[0], t_next[1]), std::min(t_next[2], t_leave));
        if constexpr (kCount) ++visits;
        const std::uint32_t c = g.cell_index(cell[0], cell[1], cell[2]);
        const std::uint32_t* ids = g.prim_ids.data();
        if (visit(ids + g.cell_begin[c], ids + g.cell_begin[c + 1], t_exit)) break;
        if (t_exit >= t_leave) break;
        const int a = t_next[0] < t_next[1] ? (t_next[0] < t_next[2] ? 0 : 2) : (t_next[1] < t_next[2] ? 1 : 2);
        cell[a] += step[a];
        if (cell[a] == out[a]) break;
        t_next[a] = (g.plane(a, cell[a] + (step[a] > 0 ? 1 : 0)) - r.org[a]) * inv[a];
    }
    return visits;
}

template <bool kCount>
std::uint64_t walk(const UniformGrid& grid, const Ray& r, auto& candidates) {
    return grid.is_empty() ? 0 : walk_cells<kCount>(grid, r, candidates);
}

}  // namespace

void grid_intersect(const UniformGrid& grid, const Scene& scene, std::span<const Ray> rays, std::span<Hit> hits,
                    TraceCounters* counters) {
    if (counters)
        closest_hits<true>(scene, rays, hits, counters, [&](const Ray& r, auto& c) { return walk<true>(grid, r, c); });
    else
        closest_hits<false>(scene, rays, hits, nullptr, [&](const Ray& r, auto& c) { return walk<false>(grid, r, c); });
}

void grid_occluded(const UniformGrid& grid, const Scene& scene, std::span<const Ray> rays,
                   std::span<std::uint8_t> occluded, TraceCounters* counters) {
    if (counters)
        any_hits<true>(scene, rays, occluded, counters, [&](const Ray& r, auto& c) { return walk<true>(grid, r, c); });
    else
        any_hits<false>(scene, rays, occluded, nullptr, [&](const Ray& r, auto& c) { return walk<false>(grid, r, c); });
}

}  // namespace lsb
