#pragma once
/// Exact primitive/box overlap tests for binning (grid, octree, N-tree). Evaluated in double
/// on a box that the builder has enlarged by binning_margin(), so a primitive is binned into
/// every cell a float hit point on it can be computed in.
#include <algorithm>
#include <cmath>

#include "core/aabb.h"
#include "core/sphere.h"
#include "core/triangle.h"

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

/// The separating-axis test of triangle_overlaps_box with the triangle set up once for many
/// boxes: the 13 axes and the triangle's interval on each are computed at construction, and
/// boxes are tested a row at a time (begin_row() does what boxes with the same y and z bounds
/// share, overlaps_in_row() the rest). Conservative: a box is rejected only when an axis's gap
/// exceeds a slack that bounds every rounding error (DESIGN.md, "Binning margin").
class TriangleBoxTester {
public:
    static constexpr int kXAxes = 7;  ///< axes with an x part: the normal, edge x Y, edge x Z

    explicit TriangleBoxTester(const Triangle& tri) {
        const double v[3][3] = {{tri.a.x, tri.a.y, tri.a.z}, {tri.b.x, tri.b.y, tri.b.z}, {tri.c.x, tri.c.y, tri.c.z}};
        double vmax = 0;
        for (int a = 0; a < 3; ++a) {
            lo_[a] = std::min({tri.a[a], tri.b[a], tri.c[a]});
            hi_[a] = std::max({tri.a[a], tri.b[a], tri.c[a]});
            vmax = std::max({vmax, std::fabs(double(lo_[a])), std::fabs(double(hi_[a]))});
        }
        vmax_ = vmax;
        double e[3][3];
        for (int i = 0; i < 3; ++i)
            for (int a = 0; a < 3; ++a) e[i][a] = v[(i + 1) % 3][a] - v[i][a];
        auto set = [&](Axis& ax, double x, double y, double z) {
            ax.l[0] = x, ax.l[1] = y, ax.l[2] = z;
            const double p0 = x * v[0][0] + y * v[0][1] + z * v[0][2];
            const double p1 = x * v[1][0] + y * v[1][1] + z * v[1][2];
            const double p2 = x * v[2][0] + y * v[2][1] + z * v[2][2];
            ax.pmin = std::min({p0, p1, p2});
            ax.pmax = std::max({p0, p1, p2});
            ax.l1 = std::fabs(x) + std::fabs(y) + std::fabs(z);
        };
        // The plane first: it rejects most cells of a large triangle.
        set(x_axes_[0], e[0][1] * e[1][2] - e[0][2] * e[1][1], e[0][2] * e[1][0] - e[0][0] * e[1][2],
            e[0][0] * e[1][1] - e[0][1] * e[1][0]);
        for (int i = 0; i < 3; ++i) {
            set(yz_axes_[i], 0.0, e[i][2], -e[i][1]);       // edge x X
            set(x_axes_[1 + i], -e[i][2], 0.0, e[i][0]);    // edge x Y
            set(x_axes_[4 + i], e[i][1], -e[i][0], 0.0);    // edge x Z
        }
    }

    /// What the boxes of one row share: the thresholds of the 7 axes with an x part.
    struct Row {
        double below[kXAxes] = {}, above[kXAxes] = {};  // separated when x part < below or > above
    };

    /// The part of the test that depends on y and z only, for boxes whose x bounds all lie in
    /// [x_min, x_max]; false when no box of the row overlaps the triangle.
    bool begin_row(float y0, float y1, float z0, float z1, float x_min, float x_max, Row& row) const {
        if (lo_[1] > y1 || hi_[1] < y0 || lo_[2] > z1 || hi_[2] < z0) return false;
        const double b = std::max({vmax_, double(std::fabs(y0)), double(std::fabs(y1)), double(std::fabs(z0)),
                                   double(std::fabs(z1)), double(std::fabs(x_min)), double(std::fabs(x_max))});
        const double scale = kSlackUlps * 0x1p-53 * b;
        for (const Axis& ax : yz_axes_) {
            const double lo = yz_part(ax, y0, y1, z0, z1, false), hi = yz_part(ax, y0, y1, z0, z1, true);
            const double slack = ax.l1 * scale;
            if (lo > ax.pmax + slack || hi < ax.pmin - slack) return false;
        }
        for (int k = 0; k < kXAxes; ++k) {
            const Axis& ax = x_axes_[k];
            const double slack = ax.l1 * scale;
            row.above[k] = (ax.pmax + slack) - yz_part(ax, y0, y1, z0, z1, false);
            row.below[k] = (ax.pmin - slack) - yz_part(ax, y0, y1, z0, z1, true);
        }
        return true;
    }

    /// Whether the box [x0, x1] of a row that begin_row() accepted overlaps the triangle.
    /// Every comparison is monotone in x0 and x1 (rounding is monotone), so along a row of
    /// boxes ordered by x the boxes that overlap are consecutive.
    bool overlaps_in_row(const Row& row, float x0, float x1) const {
        if (lo_[0] > x1 || hi_[0] < x0) return false;
        const double dx0 = x0, dx1 = x1;
        for (int k = 0; k < kXAxes; ++k) {
            const double a = x_axes_[k].l[0] * dx0, b = x_axes_[k].l[0] * dx1;
            if (std::min(a, b) > row.above[k] || std::max(a, b) < row.below[k]) return false;
        }
        return true;
    }

    bool overlaps(const Aabb& box) const {
        Row row;
        return begin_row(box.lo.y, box.hi.y, box.lo.z, box.hi.z, box.lo.x, box.hi.x, row) &&
               overlaps_in_row(row, box.lo.x, box.hi.x);
    }

    /// The slack, in units of rounding of |L|_1 * B (B the largest coordinate magnitude): the
    /// computed gap's error is below ~12 units (DESIGN.md, "Binning margin"); 32 leaves room.
    static constexpr double kSlackUlps = 32.0;

private:
    struct Axis {
        double l[3];
        double pmin, pmax, l1;
    };
    /// The smallest (upper = false) or largest projection of [y0, y1] x [z0, z1] on the
    /// axis's y and z components.
    static double yz_part(const Axis& ax, float y0, float y1, float z0, float z1, bool upper) {
        const double a = ax.l[1] * double(y0), b = ax.l[1] * double(y1);
        const double c = ax.l[2] * double(z0), d = ax.l[2] * double(z1);
        return upper ? std::max(a, b) + std::max(c, d) : std::min(a, b) + std::min(c, d);
    }

    float lo_[3], hi_[3];  // the triangle's bounds
    double vmax_;          // its largest coordinate magnitude
    Axis yz_axes_[3];      // edge x X: no x part
    Axis x_axes_[kXAxes];  // the normal, edge x Y, edge x Z
};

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
