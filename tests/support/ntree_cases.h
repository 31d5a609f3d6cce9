#pragma once
// The N-tree tests' cases: small synthetic scenes (a soup, a closed mesh, spheres, clusters, a
// flat scene, one far from the origin, one triangle, a degenerate one, an empty one), each with
// rays chosen to hit the corner cases of the traversal: origins inside, on the root boundary and
// on child-cell planes, axis-parallel directions, tnear > 0 and finite tfar. Shared by the tests
// of the N-tree's modules (test_ntree_traversal.cpp, test_ntree_builder.cpp, ...).
#include <random>
#include <string>
#include <vector>

#include "core/scene.h"

namespace lsb::testing {

using Rng = std::mt19937;

/// A float uniformly in [lo, hi).
float uniform(Rng& rng, float lo, float hi);

struct NTreeCase {
    std::string name;
    Scene scene;
    std::vector<Ray> rays;
    bool rays_from_inside_must_hit = false;  ///< the first `inside_rays` rays
    std::size_t inside_rays = 0;
};

/// Every case, built once.
const std::vector<NTreeCase>& ntree_cases();
/// The case of that name, for the tests that need its particular layout.
const NTreeCase& ntree_case(const std::string& name);

}  // namespace lsb::testing
