#pragma once
/// The watertight ray/triangle test of Woop, Benthin and Wald (JCGT 2013), shared by every
/// in-house structure so that they agree bit for bit. Both faces are hit; a triangle whose
/// projected determinant is zero (degenerate) is never hit.
#include <cmath>
#include <utility>

#include "core/ray.h"

namespace lsb {

/// Per-ray set-up of the watertight test: the axis permutation and shear.
struct WatertightRay {
    Vec3 org, dir;
    int kx = 0, ky = 1, kz = 2;
    float sx = 0, sy = 0, sz = 1;

    explicit WatertightRay(const Ray& r) : org(r.org), dir(r.dir) {
        kz = max_axis(abs(r.dir));
        kx = (kz + 1) % 3;
        ky = (kx + 1) % 3;
        if (r.dir[kz] < 0.0f) std::swap(kx, ky);  // keep the winding
        // A component at most 2^-40 of the largest counts as 0, as the walks count it parallel
        // (DESIGN.md, "The supported range"): sheared by it, a ray in a triangle's plane would
        // be decided by subnormal noise instead of the exact zero of its degenerate projection.
        const float negligible = negligible_component(r.dir);
        for (int a = 0; a < 3; ++a)
            if (std::fabs(dir[a]) <= negligible) dir[a] = 0.0f;
        sx = dir[kx] / dir[kz];
        sy = dir[ky] / dir[kz];
        sz = 1.0f / dir[kz];
    }
};

struct Triangle {
    Vec3 a, b, c;
};

/// t of a hit the watertight edge test has accepted, from the plane equation in double (the
/// float form loses accuracy at grazing incidence: DESIGN.md, "Exactness"); the float form
/// remains for a ray lying in the triangle's plane.
inline float hit_distance(const WatertightRay& w, const Triangle& tri, float u, float v, float e, float det) {
    const double ox = w.org.x, oy = w.org.y, oz = w.org.z;
    const double e1x = double(tri.b.x) - tri.a.x, e1y = double(tri.b.y) - tri.a.y, e1z = double(tri.b.z) - tri.a.z;
    const double e2x = double(tri.c.x) - tri.a.x, e2y = double(tri.c.y) - tri.a.y, e2z = double(tri.c.z) - tri.a.z;
    const double nx = e1y * e2z - e1z * e2y, ny = e1z * e2x - e1x * e2z, nz = e1x * e2y - e1y * e2x;
    const double dn = double(w.dir.x) * nx + double(w.dir.y) * ny + double(w.dir.z) * nz;
    if (dn != 0.0)
        return float(((tri.a.x - ox) * nx + (tri.a.y - oy) * ny + (tri.a.z - oz) * nz) / dn);
    const Vec3 a = tri.a - w.org, b = tri.b - w.org, c = tri.c - w.org;
    const float az = w.sz * a[w.kz], bz = w.sz * b[w.kz], cz = w.sz * c[w.kz];
    return (u * az + v * bz + e * cz) / det;
}

/// Distance t along the ray to the triangle, or false on a miss. The caller filters t
/// against its interval, so the value never depends on traversal state.
inline bool intersect_triangle(const WatertightRay& w, const Triangle& tri, float& t_out) {
    const Vec3 a = tri.a - w.org, b = tri.b - w.org, c = tri.c - w.org;
    const float ax = a[w.kx] - w.sx * a[w.kz], ay = a[w.ky] - w.sy * a[w.kz];
    const float bx = b[w.kx] - w.sx * b[w.kz], by = b[w.ky] - w.sy * b[w.kz];
    const float cx = c[w.kx] - w.sx * c[w.kz], cy = c[w.ky] - w.sy * c[w.kz];
    float u = cx * by - cy * bx;
    float v = ax * cy - ay * cx;
    float e = bx * ay - by * ax;
    if (u == 0.0f || v == 0.0f || e == 0.0f) {
        // An edge passes through the ray: decide in double, as the paper prescribes.
        u = float(double(cx) * double(by) - double(cy) * double(bx));
        v = float(double(ax) * double(cy) - double(ay) * double(cx));
        e = float(double(bx) * double(ay) - double(by) * double(ax));
    }
    if ((u < 0.0f || v < 0.0f || e < 0.0f) && (u > 0.0f || v > 0.0f || e > 0.0f)) return false;
    const float det = u + v + e;
    if (det == 0.0f) return false;
    t_out = hit_distance(w, tri, u, v, e, det);
    return !std::isnan(t_out);
}

/// Unnormalised geometric normal (b - a) x (c - a).
inline Vec3 triangle_normal(const Triangle& tri) { return cross(tri.b - tri.a, tri.c - tri.a); }

}  // namespace lsb
