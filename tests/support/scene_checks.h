#pragma once
// Checks on loaded scenes shared by the io tests: coordinates within a relative tolerance, the
// count of zero-area triangles, and how much of a camera view hits the scene.
#include <cstddef>
#include <string>

#include "core/accel.h"
#include "core/camera.h"
#include "core/scene.h"

namespace lsb::testing {

/// Every coordinate of `actual` within `relative` (of max(1, |expected|)) of `expected`.
void expect_vec_near(Vec3 actual, Vec3 expected, double relative, const std::string& what);

/// The scene's zero-area triangles.
std::size_t degenerate_count(const Scene& scene);

struct ViewCoverage {
    double hit = 0;     ///< fraction of the pixels that hit anything
    double sphere = 0;  ///< fraction that hit a sphere
};

/// The view's primary rays at res x res, traced with `accel`.
ViewCoverage trace_view(const Scene& scene, const Accel& accel, const Camera& view, int res = 32);

}  // namespace lsb::testing
