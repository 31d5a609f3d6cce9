#pragma once
/// The order a batch's rays are traced in, as an experiment ('lsbench bench --order'): as
/// recorded, or sorted so that neighbours in the trace run in the same direction octant and
/// start near each other. Answers do not depend on it: TraceableRays::index keeps each ray's
/// batch position, and trace_closest/trace_occluded scatter by it.
#include <cstdint>
#include <string>

#include "core/aabb.h"
#include "harness/trace.h"

namespace lsb {

enum class RayOrder { recorded, sorted };

/// "recorded" or "sorted"; throws InputError naming both for anything else.
RayOrder parse_ray_order(const std::string& name);
std::string ray_order_name(RayOrder order);

/// The 30-bit Morton code (10 bits per axis, x in the lowest bit) of p's cell in a 1024^3 grid
/// over `bounds`; a point outside is clamped to the nearest cell, a flat axis is cell 0.
std::uint32_t morton_code(Vec3 p, const Aabb& bounds);

/// The sort key of a ray: its direction octant (bit a set when the direction along axis a is
/// negative) above the Morton code of its origin.
std::uint64_t ray_order_key(const Ray& ray, const Aabb& bounds);

/// `rays` sorted by ray_order_key, stable (equal keys keep their recorded order), each ray
/// with its batch index.
TraceableRays sorted_by_octant_and_origin(const TraceableRays& rays, const Aabb& bounds);

}  // namespace lsb
