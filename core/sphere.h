#pragma once
/// Robust ray/sphere test (Haines et al., Ray Tracing Gems, chapter 7): the discriminant from
/// the distance of the centre to the line and the roots from the stable quadratic form.
#include <cmath>
#include <utility>

#include "core/ray.h"

namespace lsb {

struct Sphere {
    Vec3 center;
    float radius = 0;
};

/// The two parameters t0 <= t1 where the ray's line meets the sphere, or false.
inline bool sphere_roots(const Ray& r, const Sphere& s, float& t0, float& t1) {
    const Vec3 f = r.org - s.center;
    const float a = dot(r.dir, r.dir);
    const float b = -dot(f, r.dir);               // -b/2 of the textbook form
    const Vec3 l = f + r.dir * (b / a);           // centre to the closest point of the line
    const float disc = a * (s.radius * s.radius - dot(l, l));  // b^2 - ac, cancellation-free
    if (!(disc >= 0.0f)) return false;
    const float q = b + std::copysign(std::sqrt(disc), b);
    const float c = dot(f, f) - s.radius * s.radius;
    t0 = q != 0.0f ? c / q : 0.0f;
    t1 = q / a;
    if (t0 > t1) std::swap(t0, t1);
    return true;
}

/// The first of two roots t0 <= t1 in [tnear, tfar], or false.
inline bool nearest_root_in(float t0, float t1, float tnear, float tfar, float& t_out) {
    if (t0 >= tnear && t0 <= tfar) { t_out = t0; return true; }
    if (t1 >= tnear && t1 <= tfar) { t_out = t1; return true; }
    return false;
}

/// Nearest t in [tnear, tfar] where the ray meets the sphere, or false. A ray starting
/// inside meets the far side.
inline bool intersect_sphere(const Ray& r, const Sphere& s, float tnear, float tfar, float& t_out) {
    float t0, t1;
    return sphere_roots(r, s, t0, t1) && nearest_root_in(t0, t1, tnear, tfar, t_out);
}

inline Aabb sphere_bounds(const Sphere& s) {
    return {s.center - Vec3(s.radius), s.center + Vec3(s.radius)};
}

}  // namespace lsb
