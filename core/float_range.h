#pragma once
/// The coordinates lsbench supports (DESIGN.md, "The supported range"): scenes and rays inside
/// it are traced correctly by every structure and by Embree; outside it they are refused
/// before any structure or Embree sees them. The limits keep every float the intersectors and
/// walks form, products of up to three coordinate differences included, far from overflow and
/// from the subnormal range.
#include <cmath>
#include <string>

#include "core/aabb.h"
#include "core/ray.h"

namespace lsb {

/// Every scene coordinate (vertices, sphere centre +- radius) within +-2^38 (2.7e11).
inline constexpr float kMaxSceneCoordinate = 0x1p38f;
/// The scene's largest extent, when not 0 (a point: nothing can be hit), at least 2^-32 (2.3e-10).
inline constexpr float kMinSceneExtent = 0x1p-32f;
/// Every ray origin coordinate within +-2^41 (2.2e12): 8 times the scene limit, room for the
/// default camera (at most 5.8 scene radii from the centre) and far cameras.
inline constexpr float kMaxRayOrigin = 0x1p41f;
/// A ray direction's largest |component| within [2^-20, 2^20] (9.5e-7 .. 1.0e6).
inline constexpr float kMinRayDirection = 0x1p-20f, kMaxRayDirection = 0x1p20f;

/// The limits as a message names them.
inline std::string scene_range_text() {
    return "scene coordinates within +-2^38 (2.7e11), and a largest extent of 0 or at least 2^-32 (2.3e-10)";
}
inline std::string ray_range_text() {
    return "ray origins within +-2^41 (2.2e12), directions whose largest |component| is within "
           "[2^-20, 2^20] (9.5e-7 .. 1.0e6)";
}

/// Whether a box of scene geometry is inside the range (an empty box is).
inline bool scene_box_in_range(const Aabb& b) {
    if (b.is_empty()) return true;
    if (!(max_component(max(abs(b.lo), abs(b.hi))) <= kMaxSceneCoordinate)) return false;
    const float extent = max_component(b.extent());
    return extent == 0.0f || extent >= kMinSceneExtent;
}

/// Whether a traceable ray (core/ray.h) is inside the range.
inline bool ray_in_range(const Ray& r) {
    const float dir = max_component(abs(r.dir));
    return max_component(abs(r.org)) <= kMaxRayOrigin && dir >= kMinRayDirection && dir <= kMaxRayDirection;
}

}  // namespace lsb
