#pragma once
/// The one primitive intersector every in-house structure calls: dispatch on the id.
#include <cmath>
#include <limits>
#include <optional>

#include "core/leaf_blocks.h"
#include "core/scene.h"

namespace lsb {

/// A ray with the per-ray set-up of the shared intersectors. They compute from `frame`: the
/// ray itself, or for a ray whose origin is far from the scene the same line from a point
/// near it (core/far_ray.h), with t converted back to the ray's own parameter.
struct PreparedRay {
    Ray ray;     ///< the ray; [ray.tnear, ray.tfar] filters every hit
    Ray frame;   ///< what the intersectors (and a far ray's walk) compute from
    WatertightRay watertight;  ///< of `frame`
    float shift = 0;           ///< t of frame's origin on `ray`'s line (far rays)
    bool far = false;
    bool misses_scene = false;  ///< a far ray whose segment misses the scene's box: no hit

    /// The ray as it is, near or far: for a walk's own ray and for tests of one primitive.
    explicit PreparedRay(const Ray& r) : ray(r), frame(r), watertight(r) {}
    /// The form every structure and the brute force use: far origins get their near frame.
    PreparedRay(const Scene& scene, const Ray& r) : PreparedRay(r) {
        if (!scene.far_rays.is_far(r)) return;
        far = true;
        if (const std::optional<NearFrame> near = scene.far_rays.near_frame(r)) {
            frame = near->ray;
            watertight = WatertightRay(frame);
            shift = near->shift;
        } else {
            misses_scene = true;
            ray.tfar = -std::numeric_limits<float>::infinity();  // every hit filtered out
        }
    }
    /// t of the frame to t of the ray: one rounding of the exact sum.
    float to_ray_t(float t_frame) const { return float(double(shift) + double(t_frame)); }
};

/// t of the hit of primitive `prim` in [tnear, tfar], or false.
inline bool intersect_primitive(const Scene& scene, std::uint32_t prim, const PreparedRay& pr,
                                float tnear, float tfar, float& t) {
    if (prim < scene.triangle_count()) {
        if (scene.degenerate[prim]) return false;
        float th;
        if (!intersect_triangle(pr.watertight, scene.triangles[prim], th)) return false;
        if (pr.far) th = pr.to_ray_t(th);
        if (!(th >= tnear && th <= tfar)) return false;
        t = th;
        return true;
    }
    if (!pr.far) return intersect_sphere(pr.ray, scene.sphere(prim), tnear, tfar, t);
    float t0, t1;
    if (!sphere_roots(pr.frame, scene.sphere(prim), t0, t1)) return false;
    return nearest_root_in(pr.to_ray_t(t0), pr.to_ray_t(t1), tnear, tfar, t);
}

/// intersect_primitive for lane `lane` of a leaf block (far rays too): the same test on the
/// same floats, read from the block's rows (the lines the pre-test just loaded) instead of the scene. Blocks hold
/// no degenerate triangle.
inline bool intersect_block_lane(const Scene& scene, const PrimBlock& block, std::uint32_t lane, const PreparedRay& pr,
                                 float tnear, float tfar, float& t) {
    if (block.id[lane] < scene.triangle_count()) {
        float th;
        if (!intersect_triangle(pr.watertight, block.triangle(lane), th)) return false;
        if (pr.far) th = pr.to_ray_t(th);
        if (!(th >= tnear && th <= tfar)) return false;
        t = th;
        return true;
    }
    if (!pr.far) return intersect_sphere(pr.ray, block.sphere(lane), tnear, tfar, t);
    float t0, t1;
    if (!sphere_roots(pr.frame, block.sphere(lane), t0, t1)) return false;
    return nearest_root_in(pr.to_ray_t(t0), pr.to_ray_t(t1), tnear, tfar, t);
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

/// Geometric unit normal of a primitive at a point on it (for shading and bounces). A
/// triangle's cross product is a product of two edges: its float square overflows for edges
/// beyond about 2^31 and is subnormal below 2^-32, both inside the supported range, so such
/// a triangle's normal is normalized in double.
inline Vec3 geometric_normal(const Scene& scene, std::uint32_t prim, Vec3 p) {
    if (prim >= scene.triangle_count()) return normalize(p - scene.sphere(prim).center);
    const Triangle& tri = scene.triangles[prim];
    const Vec3 n = triangle_normal(tri);
    const float len2 = dot(n, n);
    if (len2 >= std::numeric_limits<float>::min() && len2 <= std::numeric_limits<float>::max()) return normalize(n);
    const double ux = double(tri.b.x) - tri.a.x, uy = double(tri.b.y) - tri.a.y, uz = double(tri.b.z) - tri.a.z;
    const double vx = double(tri.c.x) - tri.a.x, vy = double(tri.c.y) - tri.a.y, vz = double(tri.c.z) - tri.a.z;
    const double nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
    const double len = std::sqrt(nx * nx + ny * ny + nz * nz);
    return {float(nx / len), float(ny / len), float(nz / len)};
}

}  // namespace lsb
