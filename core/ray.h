#pragma once
/// Ray, hit record and the tie rule every in-house structure shares (HARNESS.md, "Exactness").
#include <cmath>
#include <cstdint>
#include <limits>

#include "core/aabb.h"
#include "core/vec.h"

namespace lsb {

/// 32 bytes, the layout of a ray in a batch file (rays/batch_file.h).
struct Ray {
    Vec3 org;
    float tnear = 0.0f;
    Vec3 dir;
    float tfar = std::numeric_limits<float>::infinity();
};
static_assert(sizeof(Ray) == 32);

inline constexpr std::uint32_t kNoHit = 0xffffffffu;

struct Hit {
    float t = std::numeric_limits<float>::infinity();
    std::uint32_t prim = kNoHit;
    bool found() const { return prim != kNoHit; }
};

/// The tie rule: a candidate replaces the current hit when it is nearer, or equally near
/// with a smaller primitive id. Makes closest-hit independent of traversal order.
inline bool is_closer(float t, std::uint32_t prim, const Hit& current) {
    return t < current.t || (t == current.t && prim < current.prim);
}

/// A ray any structure can trace: finite origin and direction, non-zero direction,
/// tnear >= 0 and tnear <= tfar (tfar may be +inf). Anything else traces as a miss.
/// Direction components at most this are counted as 0 (parallel) by the walks and the triangle
/// test alike: 2^-40 of the largest (DESIGN.md, "The supported range").
inline float negligible_component(const Vec3& dir) { return max_component(abs(dir)) * 0x1p-40f; }

inline bool is_traceable(const Ray& r) {
    if (!is_finite(r.org) || !is_finite(r.dir)) return false;
    if (r.dir.x == 0.0f && r.dir.y == 0.0f && r.dir.z == 0.0f) return false;
    if (std::isnan(r.tnear) || std::isnan(r.tfar)) return false;
    return r.tnear >= 0.0f && r.tnear <= r.tfar && std::isfinite(r.tnear);
}

/// Parametric entry and exit of a ray's line with a box (slab test), clipped to
/// [tnear, tfar]. Returns false when the interval is empty. inv_dir may hold infinities
/// (axis-parallel rays); the NaN from 0 * inf is handled by the min/max order.
inline bool clip_to_box(const Aabb& box, Vec3 org, Vec3 inv_dir, float tnear, float tfar,
                        float& t_enter, float& t_exit) {
    float t0 = tnear, t1 = tfar;
    for (int a = 0; a < 3; ++a) {
        float ta = (box.lo[a] - org[a]) * inv_dir[a];
        float tb = (box.hi[a] - org[a]) * inv_dir[a];
        if (ta > tb) std::swap(ta, tb);
        // NaN (origin on the slab plane of an axis-parallel ray) leaves the bound unchanged.
        t0 = ta > t0 ? ta : t0;
        t1 = tb < t1 ? tb : t1;
    }
    t_enter = t0;
    t_exit = t1;
    return t0 <= t1;
}

}  // namespace lsb
