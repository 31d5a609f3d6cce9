// Checks on loaded scenes shared by the io tests (scene_checks.h).
#include "tests/support/scene_checks.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace lsb::testing {

void expect_vec_near(Vec3 actual, Vec3 expected, double relative, const std::string& what) {
    for (int a = 0; a < 3; ++a)
        EXPECT_NEAR(actual[a], expected[a], relative * std::max(1.0, double(std::fabs(expected[a])))) << what << " axis " << a;
}

std::size_t degenerate_count(const Scene& scene) {
    std::size_t n = 0;
    for (std::uint8_t d : scene.degenerate) n += d;
    return n;
}

ViewCoverage trace_view(const Scene& scene, const Accel& accel, const Camera& view, int res) {
    std::vector<Ray> rays;
    for (int y = 0; y < res; ++y)
        for (int x = 0; x < res; ++x) rays.push_back(view.primary_ray(x, y, res));
    std::vector<Hit> hits(rays.size());
    accel.intersect(rays, hits, nullptr);
    ViewCoverage c;
    for (const Hit& h : hits) {
        c.hit += h.found();
        c.sphere += h.found() && scene.is_sphere(h.prim);
    }
    c.hit /= double(hits.size());
    c.sphere /= double(hits.size());
    return c;
}

}  // namespace lsb::testing
