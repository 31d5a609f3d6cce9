#pragma once
// Small synthetic scenes and rays for the tests (deterministic: fixed seeds).
#include <cstdint>
#include <random>
#include <vector>

#include "core/scene.h"

namespace lsb::test_scenes {

/// Closed, watertight icosphere of `subdivisions` levels around `center` (shared vertices).
Scene icosphere(int subdivisions, Vec3 center = Vec3(0), float radius = 1.0f);
/// `count` random triangles in the unit cube, of edge about `size`.
Scene triangle_soup(int count, float size, std::uint32_t seed);
/// Adds `count` random spheres in the unit cube with radii up to max_radius.
void add_random_spheres(Scene& scene, int count, float max_radius, std::uint32_t seed);
/// Random rays: origins in [-0.5, 1.5]^3, uniform directions.
std::vector<Ray> random_rays(int count, std::uint32_t seed);
/// Rays through the scene bounds from outside, aimed at random points inside.
std::vector<Ray> aimed_rays(const Scene& scene, int count, std::uint32_t seed);

}  // namespace lsb::test_scenes
