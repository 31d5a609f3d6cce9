#pragma once
/// The paper's workload (section 4): primary rays of a view, the mirror reflections of up to
/// ten bounces (every surface reflects), and one shadow ray per hit point and light.
#include <functional>
#include <span>
#include <vector>

#include "core/scene.h"
#include "rays/batch_file.h"

namespace lsb {

struct RecordConfig {
    int resolution = 512;
    int bounces = 10;  ///< 0..kMaxBounces
    int lights = 3;    ///< the first `lights` of the scene's lights
    int view = 0;
};

/// Closest hits of a span of rays; recording is deterministic when the tracer is.
using ClosestTracer = std::function<void(std::span<const Ray>, std::span<Hit>)>;

/// Records primary, bounce1..bounceB and shadow. Shadow rays go only to lights on the side
/// of the surface the ray came from (a light behind the surface contributes nothing).
std::vector<RayBatch> record_workload(const Scene& scene, const ClosestTracer& trace, const RecordConfig& config);

/// Hit point of a ray on a primitive, put back onto the primitive where that is exact
/// (spheres: re-projected onto the surface).
Vec3 hit_point(const Scene& scene, const Ray& ray, const Hit& hit);
/// Origin offset from a surface point along the normal n that faces the new ray
/// (Waechter and Binder, Ray Tracing Gems, chapter 6), so it does not re-hit the surface.
/// Their constants assume a scene of size about 1: for a scene whose magnitude (largest
/// |coordinate| or diagonal) is below 1/32, the near-origin offset and its threshold shrink
/// with it, so that a tiny scene's bounces and shadow rays start next to its surfaces.
Vec3 offset_origin(Vec3 p, Vec3 n, float scene_magnitude = 1.0f);
/// The magnitude offset_origin takes: the larger of the largest |coordinate| and the diagonal.
float scene_magnitude(const Aabb& bounds);

}  // namespace lsb
