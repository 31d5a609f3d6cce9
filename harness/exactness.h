#pragma once
/// The exactness rule of HARNESS.md: a structure's answer against Embree's, per ray.
#include "core/scene.h"

namespace lsb {

enum class Verdict { match, tie, mismatch };

/// Float ulps of the magnitudes involved that the tolerance allows on top of its absolute
/// part: Embree's float computation of the same hit is off by up to about 5 of them
/// (DESIGN.md, "The tolerance against Embree").
inline constexpr double kToleranceUlps = 8;

struct ExactnessRule {
    double absolute = 0;   ///< scene units: the relative tolerance times the scene diagonal
    double magnitude = 0;  ///< the scene's largest |coordinate| or its diagonal, the larger
    /// The tolerance in scene units at the point of parameter t of `ray`: the absolute part
    /// plus kToleranceUlps ulps (2^-23 each) of |origin| (max norm) + t |dir| + magnitude.
    double at(const Ray& ray, float t) const;
    /// absolute = relative * scene diagonal.
    static ExactnessRule for_scene(const Scene& scene, float relative = 1e-5f);
};

/// True when the ray's segment passes within the tolerance (at the hit t) of the primitive's
/// boundary (a triangle's edges, a sphere's silhouette), or the hit lies within it of either
/// end of the segment (tnear, or a finite tfar).
bool grazes(const Scene& scene, const ExactnessRule& rule, const Ray& ray, std::uint32_t prim, float t);

/// True when the point of parameter t of the ray lies within the tolerance of primitive `prim`
/// (a triangle's closest point, a sphere's surface); false for an id the scene does not have.
bool lies_on(const Scene& scene, const ExactnessRule& rule, const Ray& ray, std::uint32_t prim, float t);

/// Closest hit: both miss, or the same primitive within tolerance, match; another primitive
/// at the same t within tolerance that lies there (lies_on), or a disagreement on a grazing
/// ray, is a tie.
Verdict compare_closest(const Scene& scene, const ExactnessRule& rule, const Ray& ray, const Hit& ours,
                        const Hit& reference);

/// Any hit: `occluder` is the closest hit in [tnear, tfar] of the side that reports
/// occlusion (only read when the answers differ); a grazing occluder, or one within
/// tolerance of tfar, makes the disagreement a tie.
Verdict compare_occluded(const Scene& scene, const ExactnessRule& rule, const Ray& ray, bool ours, bool reference,
                         const Hit& occluder);

}  // namespace lsb
