#include "harness/exactness.h"

#include <algorithm>
#include <cmath>

namespace lsb {
namespace {

/// The rule's geometry in double: the float inputs are exact there, so only the tolerance
/// decides, not the rounding of the check itself.
struct D3 {
    double x, y, z;
    explicit D3(Vec3 v) : x(v.x), y(v.y), z(v.z) {}
    D3(double x_, double y_, double z_) : x(x_), y(y_), z(z_) {}
};
D3 operator+(D3 a, D3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
D3 operator-(D3 a, D3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
D3 operator*(D3 a, double s) { return {a.x * s, a.y * s, a.z * s}; }
double dot(D3 a, D3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
D3 cross(D3 a, D3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
double norm(D3 a) { return std::sqrt(dot(a, a)); }

/// Closest point of the segment a + s (b - a), s in [0, 1], to the point p.
double point_segment_distance(D3 p, D3 a, D3 b) {
    const D3 ab = b - a;
    const double len2 = dot(ab, ab);
    const double s = len2 > 0.0 ? std::clamp(dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
    return norm(p - (a + ab * s));
}

/// Distance between the ray's segment o + t d, t in [t0, t1] (t1 may be infinite), and the
/// segment [a, b]: the minimum of a convex quadratic over a box, at its critical point when
/// that is inside, else on a side, where it is a one-variable clamp.
double ray_segment_distance(D3 o, D3 d, double t0, double t1, D3 a, D3 b) {
    const D3 e = b - a;
    const double dd = dot(d, d), ee = dot(e, e), de = dot(d, e);
    auto ray_point = [&](double t) { return o + d * std::clamp(t, t0, t1); };
    auto on_ray = [&](D3 p) { return ray_point(dot(p - o, d) / dd); };  // nearest ray point to p
    double best = std::min(norm(a - on_ray(a)), norm(b - on_ray(b)));
    best = std::min(best, point_segment_distance(ray_point(t0), a, b));
    if (std::isfinite(t1)) best = std::min(best, point_segment_distance(ray_point(t1), a, b));
    const double det = dd * ee - de * de;
    if (det > 0.0) {
        const D3 w = o - a;
        const double dw = dot(d, w), ew = dot(e, w);
        const double t = (de * ew - ee * dw) / det, s = (dd * ew - de * dw) / det;
        if (t >= t0 && t <= t1 && s >= 0.0 && s <= 1.0) best = std::min(best, norm((o + d * t) - (a + e * s)));
    }
    return best;
}

double dir_length(const Ray& ray) { return norm(D3(ray.dir)); }

/// Distance from p to the triangle abc: to its plane when p projects inside, else to the
/// nearest edge.
double point_triangle_distance(D3 p, D3 a, D3 b, D3 c) {
    const D3 ab = b - a, ac = c - a;
    const D3 n = cross(ab, ac);
    const double nn = dot(n, n);
    const double edges = std::min({point_segment_distance(p, a, b), point_segment_distance(p, b, c),
                                   point_segment_distance(p, c, a)});
    if (!(nn > 0.0)) return edges;  // degenerate: its edges are all of it
    // Barycentric coordinates of p's projection on the plane.
    const D3 ap = p - a;
    const double v = dot(cross(ap, ac), n) / nn, w = dot(cross(ab, ap), n) / nn;
    if (v >= 0.0 && w >= 0.0 && v + w <= 1.0) return std::fabs(dot(ap, n)) / std::sqrt(nn);
    return edges;
}

}  // namespace

double ExactnessRule::at(const Ray& ray, float t) const {
    constexpr double kUlp = 0x1p-23;
    const double reach = std::isfinite(t) ? double(t) * dir_length(ray) : 0.0;
    return absolute + kToleranceUlps * kUlp * (double(max_component(abs(ray.org))) + reach + magnitude);
}

ExactnessRule ExactnessRule::for_scene(const Scene& scene, float relative) {
    const Aabb& b = scene.bounds;
    const double diagonal = b.is_empty() ? 0.0 : norm(D3(b.hi) - D3(b.lo));
    const double largest = b.is_empty() ? 0.0 : double(max_component(max(abs(b.lo), abs(b.hi))));
    return {double(relative) * std::max(diagonal, 1e-30), std::max(largest, diagonal)};
}

bool grazes(const Scene& scene, const ExactnessRule& rule, const Ray& ray, std::uint32_t prim, float t) {
    const double tol = rule.at(ray, t), len = dir_length(ray);
    // Within tol of an end, on either side: a t far outside [tnear, tfar] is no graze (a hit
    // file can name one; a tracer that ignores the interval does).
    if (std::fabs(double(t) - ray.tnear) * len <= tol) return true;                                  // starts on it
    if (std::isfinite(ray.tfar) && std::fabs(double(ray.tfar) - t) * len <= tol) return true;  // ends on it
    if (!scene.is_sphere(prim)) {
        // Whether the segment meets the triangle flips under a perturbation of at most tol
        // only where it passes within tol of an edge, wherever along it that is (at grazing
        // incidence the point at t is ill-conditioned, the segment is not).
        const Triangle& tri = scene.triangles[prim];
        const D3 a(tri.a), b(tri.b), c(tri.c), o(ray.org), d(ray.dir);
        const double t0 = ray.tnear, t1 = ray.tfar;
        return std::min({ray_segment_distance(o, d, t0, t1, a, b), ray_segment_distance(o, d, t0, t1, b, c),
                         ray_segment_distance(o, d, t0, t1, c, a)}) <= tol;
    }
    const Sphere& s = scene.sphere(prim);
    const D3 dn = D3(ray.dir) * (1.0 / len), f = D3(s.center) - D3(ray.org);
    const double line_dist = norm(f - dn * dot(f, dn));
    return std::fabs(line_dist - s.radius) <= tol;
}

bool lies_on(const Scene& scene, const ExactnessRule& rule, const Ray& ray, std::uint32_t prim, float t) {
    if (prim >= scene.prim_count() || !std::isfinite(t)) return false;
    const D3 p = D3(ray.org) + D3(ray.dir) * double(t);
    const double tol = rule.at(ray, t);
    if (scene.is_sphere(prim)) {
        const Sphere& s = scene.sphere(prim);
        return std::fabs(norm(p - D3(s.center)) - s.radius) <= tol;
    }
    const Triangle& tri = scene.triangles[prim];
    return point_triangle_distance(p, D3(tri.a), D3(tri.b), D3(tri.c)) <= tol;
}

Verdict compare_closest(const Scene& scene, const ExactnessRule& rule, const Ray& ray, const Hit& ours,
                        const Hit& reference) {
    if (!ours.found() && !reference.found()) return Verdict::match;
    if (ours.found() && reference.found()) {
        const double gap = std::fabs(double(ours.t) - reference.t) * dir_length(ray);
        if (gap <= rule.at(ray, std::max(ours.t, reference.t))) {
            if (ours.prim == reference.prim) return Verdict::match;
            // Another primitive at the same t: a tie only where that primitive is there.
            return lies_on(scene, rule, ray, ours.prim, ours.t) ? Verdict::tie : Verdict::mismatch;
        }
        const Hit& nearer = ours.t < reference.t ? ours : reference;
        return grazes(scene, rule, ray, nearer.prim, nearer.t) ? Verdict::tie : Verdict::mismatch;
    }
    const Hit& only = ours.found() ? ours : reference;
    return grazes(scene, rule, ray, only.prim, only.t) ? Verdict::tie : Verdict::mismatch;
}

Verdict compare_occluded(const Scene& scene, const ExactnessRule& rule, const Ray& ray, bool ours, bool reference,
                         const Hit& occluder) {
    if (ours == reference) return Verdict::match;
    if (!occluder.found()) return Verdict::mismatch;
    return grazes(scene, rule, ray, occluder.prim, occluder.t) ? Verdict::tie : Verdict::mismatch;
}

}  // namespace lsb
