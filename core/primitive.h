#pragma once
/// The one primitive intersector every in-house structure calls: dispatch on the id.
#include "core/scene.h"

namespace lsb {

/// A ray with the per-ray set-up of the shared intersectors.
struct PreparedRay {
    Ray ray;
    WatertightRay watertight;
    explicit PreparedRay(const Ray& r) : ray(r), watertight(r) {}
};

/// t of the hit of primitive `prim` in [tnear, tfar], or false.
inline bool intersect_primitive(const Scene& scene, std::uint32_t prim, const PreparedRay& pr,
                                float tnear, float tfar, float& t) {
    if (prim < scene.triangle_count()) {
        if (scene.degenerate[prim]) return false;
        float th;
        if (!intersect_triangle(pr.watertight, scene.triangles[prim], th)) return false;
        if (!(th >= tnear && th <= tfar)) return false;
        t = th;
        return true;
    }
    return intersect_sphere(pr.ray, scene.sphere(prim), tnear, tfar, t);
}

/// Applies the tie rule: updates `hit` when `prim` is hit closer. Returns whether it did.
inline bool update_closest(const Scene& scene, std::uint32_t prim, const PreparedRay& pr, Hit& hit) {
    float t;
    if (!intersect_primitive(scene, prim, pr, pr.ray.tnear, hit.t < pr.ray.tfar ? hit.t : pr.ray.tfar, t))
        return false;
    if (!is_closer(t, prim, hit)) return false;
    hit.t = t;
    hit.prim = prim;
    return true;
}

/// Geometric unit normal of a primitive at a point on it (for shading and bounces).
inline Vec3 geometric_normal(const Scene& scene, std::uint32_t prim, Vec3 p) {
    if (prim < scene.triangle_count()) return normalize(triangle_normal(scene.triangles[prim]));
    return normalize(p - scene.sphere(prim).center);
}

}  // namespace lsb
