#pragma once
/// Exact primitive/box overlap tests for binning (grid, octree, N-tree). Evaluated in double
/// on a box that the builder has enlarged by binning_margin(), so a primitive is binned into
/// every cell a float hit point on it can be computed in.
#include <algorithm>
#include <cmath>

#include "aabb.h"
#include "sphere.h"
#include "triangle.h"

namespace lsb {

/// Margin by which cells are enlarged before the overlap tests: far above the rounding of a
/// float hit point anywhere in or near the scene, far below any cell size that makes sense.
inline float binning_margin(const Aabb& scene_bounds) {
    const Vec3 m = max(abs(scene_bounds.lo), abs(scene_bounds.hi));
    return 1e-5f * std::max(max_component(m), scene_bounds.diagonal()) + 1e-30f;
}

inline Aabb enlarged(const Aabb& b, float margin) { return {b.lo - Vec3(margin), b.hi + Vec3(margin)}; }

namespace detail {
struct D3 { double x, y, z; double operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); } };
inline D3 sub(Vec3 a, const D3& c) { return {double(a.x) - c.x, double(a.y) - c.y, double(a.z) - c.z}; }
inline D3 dsub(const D3& a, const D3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline D3 dcross(const D3& a, const D3& b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
inline double ddot(const D3& a, const D3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
}  // namespace detail

/// Separating-axis test of Akenine-Möller (2001): 3 box axes, the triangle normal and the
/// 9 edge cross products. Closed sets: touching counts as overlap.
inline bool triangle_overlaps_box(const Triangle& tri, const Aabb& box) {
    using namespace detail;
    const D3 c{0.5 * (double(box.lo.x) + box.hi.x), 0.5 * (double(box.lo.y) + box.hi.y),
               0.5 * (double(box.lo.z) + box.hi.z)};
    const D3 h{0.5 * (double(box.hi.x) - box.lo.x), 0.5 * (double(box.hi.y) - box.lo.y),
               0.5 * (double(box.hi.z) - box.lo.z)};
    const D3 v[3] = {sub(tri.a, c), sub(tri.b, c), sub(tri.c, c)};
    // Box axes: the triangle's bounds against the box.
    for (int a = 0; a < 3; ++a) {
        const double lo = std::min({v[0][a], v[1][a], v[2][a]}), hi = std::max({v[0][a], v[1][a], v[2][a]});
        if (lo > h[a] || hi < -h[a]) return false;
    }
    const D3 e[3] = {dsub(v[1], v[0]), dsub(v[2], v[1]), dsub(v[0], v[2])};
    auto separated = [&](const D3& axis) {
        const double p0 = ddot(v[0], axis), p1 = ddot(v[1], axis), p2 = ddot(v[2], axis);
        const double r = h.x * std::fabs(axis.x) + h.y * std::fabs(axis.y) + h.z * std::fabs(axis.z);
        return std::min({p0, p1, p2}) > r || std::max({p0, p1, p2}) < -r;
    };
    // Triangle plane.
    if (separated(dcross(e[0], e[1]))) return false;
    // Edge x box-axis cross products.
    const D3 axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (const D3& ed : e)
        for (const D3& ax : axes)
            if (separated(dcross(ed, ax))) return false;
    return true;
}

/// Arvo's test: squared distance from the centre to the box against the squared radius.
inline bool sphere_overlaps_box(const Sphere& s, const Aabb& box) {
    double d2 = 0;
    for (int a = 0; a < 3; ++a) {
        const double c = s.center[a];
        if (c < box.lo[a]) d2 += (box.lo[a] - c) * (box.lo[a] - c);
        else if (c > box.hi[a]) d2 += (c - box.hi[a]) * (c - box.hi[a]);
    }
    return d2 <= double(s.radius) * double(s.radius);
}

}  // namespace lsb
