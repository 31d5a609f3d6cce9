#include "harness/exactness.h"

#include <cmath>

namespace lsb {
namespace {

float point_segment_distance(Vec3 p, Vec3 a, Vec3 b) {
    const Vec3 ab = b - a;
    const float len2 = dot(ab, ab);
    const float s = len2 > 0.0f ? std::clamp(dot(p - a, ab) / len2, 0.0f, 1.0f) : 0.0f;
    return length(p - (a + ab * s));
}

}  // namespace

ExactnessRule ExactnessRule::for_scene(const Scene& scene, float relative) {
    return {relative * std::max(scene.bounds.diagonal(), 1e-30f)};
}

bool grazes(const Scene& scene, const Ray& ray, std::uint32_t prim, float t, float tol) {
    const float dir_len = length(ray.dir);
    if ((t - ray.tnear) * dir_len <= tol) return true;  // starts on the surface
    const Vec3 p = ray.org + ray.dir * t;
    if (!scene.is_sphere(prim)) {
        const Triangle& tri = scene.triangles[prim];
        const float d = std::min({point_segment_distance(p, tri.a, tri.b), point_segment_distance(p, tri.b, tri.c),
                                  point_segment_distance(p, tri.c, tri.a)});
        return d <= tol;
    }
    const Sphere& s = scene.sphere(prim);
    const Vec3 dn = ray.dir / dir_len;
    const Vec3 f = s.center - ray.org;
    const float line_dist = length(f - dn * dot(f, dn));
    return std::fabs(line_dist - s.radius) <= tol;
}

Verdict compare_closest(const Scene& scene, const ExactnessRule& rule, const Ray& ray, const Hit& ours,
                        const Hit& reference) {
    if (!ours.found() && !reference.found()) return Verdict::match;
    const float tol = rule.tolerance;
    const float scale = length(ray.dir);  // t is in units of the direction's length
    if (ours.found() && reference.found()) {
        const bool close = std::fabs(ours.t - reference.t) * scale <= tol;
        if (close) return ours.prim == reference.prim ? Verdict::match : Verdict::tie;
        const Hit& nearer = ours.t < reference.t ? ours : reference;
        return grazes(scene, ray, nearer.prim, nearer.t, tol) ? Verdict::tie : Verdict::mismatch;
    }
    const Hit& only = ours.found() ? ours : reference;
    return grazes(scene, ray, only.prim, only.t, tol) ? Verdict::tie : Verdict::mismatch;
}

Verdict compare_occluded(const Scene& scene, const ExactnessRule& rule, const Ray& ray, bool ours, bool reference,
                         const Hit& occluder) {
    if (ours == reference) return Verdict::match;
    if (!occluder.found()) return Verdict::mismatch;
    if ((ray.tfar - occluder.t) * length(ray.dir) <= rule.tolerance) return Verdict::tie;
    return grazes(scene, ray, occluder.prim, occluder.t, rule.tolerance) ? Verdict::tie : Verdict::mismatch;
}

}  // namespace lsb
