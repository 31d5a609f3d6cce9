#pragma once
/// The one primitive intersector every in-house structure calls: dispatch on the id.
#include "core/leaf_blocks.h"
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

/// intersect_primitive for lane `lane` of a leaf block: the same test on the same floats, read
/// from the block's rows (the lines the pre-test just loaded) instead of the scene. Blocks hold
/// no degenerate triangle.
inline bool intersect_block_lane(const Scene& scene, const PrimBlock& block, std::uint32_t lane, const PreparedRay& pr,
                                 float tnear, float tfar, float& t) {
    if (block.id[lane] < scene.triangle_count()) {
        float th;
        if (!intersect_triangle(pr.watertight, block.triangle(lane), th)) return false;
        if (!(th >= tnear && th <= tfar)) return false;
        t = th;
        return true;
    }
    return intersect_sphere(pr.ray, block.sphere(lane), tnear, tfar, t);
}

/// update_closest for lane `lane` of a leaf block.
inline bool update_closest(const Scene& scene, const PrimBlock& block, std::uint32_t lane, const PreparedRay& pr,
                           Hit& hit) {
    float t;
    if (!intersect_block_lane(scene, block, lane, pr, pr.ray.tnear, hit.t < pr.ray.tfar ? hit.t : pr.ray.tfar, t))
        return false;
    const std::uint32_t prim = block.id[lane];
    if (!is_closer(t, prim, hit)) return false;
    hit.t = t;
    hit.prim = prim;
    return true;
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
