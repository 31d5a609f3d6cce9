#pragma once
/// The exactness rule of HARNESS.md: a structure's answer against Embree's, per ray.
#include "core/scene.h"

namespace lsb {

enum class Verdict { match, tie, mismatch };

struct ExactnessRule {
    float tolerance = 0;  ///< absolute, in scene units
    /// tolerance = relative * scene diagonal.
    static ExactnessRule for_scene(const Scene& scene, float relative = 1e-5f);
};

/// True when the ray passes within `tol` of the primitive's boundary at its hit t (a
/// triangle's edges, a sphere's silhouette), or the hit lies within `tol` of the origin.
bool grazes(const Scene& scene, const Ray& ray, std::uint32_t prim, float t, float tol);

/// Closest hit: both miss, or the same primitive within tolerance, match; another primitive
/// at the same t within tolerance, or a disagreement on a grazing ray, is a tie.
Verdict compare_closest(const Scene& scene, const ExactnessRule& rule, const Ray& ray, const Hit& ours,
                        const Hit& reference);

/// Any hit: `occluder` is the closest hit in [tnear, tfar] of the side that reports
/// occlusion (only read when the answers differ); a grazing occluder, or one within
/// tolerance of tfar, makes the disagreement a tie.
Verdict compare_occluded(const Scene& scene, const ExactnessRule& rule, const Ray& ray, bool ours, bool reference,
                         const Hit& occluder);

}  // namespace lsb
