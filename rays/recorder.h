#pragma once
/// The recorded workloads. The paper's (section 4): primary rays of a view, the mirror
/// reflections of up to ten bounces (every surface reflects), and one shadow ray per hit point
/// and light. The incoherent one: cosine-weighted diffuse bounces from every hit (every
/// surface diffuse; a ray that misses ends its path), ambient-occlusion rays from the primary
/// hits, and random rays through the scene. Random numbers come from a counter-based
/// generator keyed by (seed, batch, pixel, sample), so recording is the same whatever the
/// thread count or order.
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <span>
#include <vector>

#include "core/scene.h"
#include "rays/batch_file.h"

namespace lsb {

enum class Workload { paper, diffuse, all };
/// "paper", "diffuse", "all"; nullopt for anything else.
std::optional<Workload> parse_workload(const std::string& name);

struct RecordConfig {
    int resolution = 512;
    int bounces = 10;          ///< mirror bounces, 0..kMaxBounces
    int lights = 3;            ///< the first `lights` of the scene's lights
    int view = 0;
    Workload workload = Workload::paper;
    int diffuse_bounces = 3;   ///< 1..kMaxBounces
    int ao_rays = 4;           ///< per primary hit, >= 1
    float ao_distance = 0.1f;  ///< tfar of an ao ray, as a fraction of the scene diagonal, > 0
    std::uint32_t seed = 1;
};

/// Closest hits of a span of rays; recording is deterministic when the tracer is.
using ClosestTracer = std::function<void(std::span<const Ray>, std::span<Hit>)>;

/// Records the workload's batches: paper: primary, bounce1..bounceB and shadow (shadow rays go
/// only to lights on the side of the surface the ray came from); diffuse: primary,
/// diffuse1..diffuseD, ao and random; all: both, primary once. Every ray has its RayPixel.
std::vector<RayBatch> record_workload(const Scene& scene, const ClosestTracer& trace, const RecordConfig& config);

/// Two uniform numbers in [0, 1) for (seed, stream, index, sample): a counter-based generator
/// (splitmix64 of a hash of the key), the same numbers in any order.
std::pair<float, float> random_pair(std::uint32_t seed, std::uint32_t stream, std::uint64_t index, std::uint32_t sample);
/// A cosine-weighted direction around the unit normal n, from two uniform numbers.
Vec3 cosine_direction(Vec3 n, float u1, float u2);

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
