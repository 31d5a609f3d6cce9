#pragma once
// Small synthetic scenes and ray sets for the tests, deterministic for a seed. One argument
// order throughout: the scene a generator starts from (if any), then the seed, then what
// shapes the result (counts, sizes, planes), and last a region where there is one
// (default kCentredCube).
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "core/scene.h"

namespace lsb::testing {

/// [-1, 1]^3, where most generators place what they make.
inline const Aabb kCentredCube{Vec3(-1.0f), Vec3(1.0f)};
/// [0, 1]^3.
inline const Aabb kUnitCube{Vec3(0.0f), Vec3(1.0f)};

// ---- building blocks ----

/// `s` named and finalized.
Scene finalized(Scene s, const std::string& name);
/// Appends one triangle with its own three vertices (not finalized).
void add_triangle(Scene& s, Vec3 a, Vec3 b, Vec3 c);
/// Appends the triangles and spheres of `from` to `into` (not finalized): a scene made of parts.
void append(Scene& into, const Scene& from);
/// A point uniformly in the box [lo, hi].
Vec3 random_point(std::mt19937& rng, Vec3 lo, Vec3 hi);
/// A uniformly distributed unit direction.
Vec3 random_direction(std::mt19937& rng);

// ---- scenes ----

/// `count` random triangles with a corner in `region` and edges of random length up to
/// `size`; every 37th is degenerate (two equal corners).
Scene triangle_soup(std::uint32_t seed, int count, float size, const Aabb& region = kCentredCube);
/// `count` spheres centred in `region`, radii from 0.01 to `max_radius`.
Scene random_spheres(std::uint32_t seed, int count, float max_radius, const Aabb& region = kCentredCube);
/// A soup of 150 triangles and 60 small spheres in kCentredCube, with a big sphere among them.
Scene mixed_scene(std::uint32_t seed);
/// Everything at z = 0: a tessellated square and random triangles in the plane.
Scene flat_scene(std::uint32_t seed);
Scene single_triangle();
/// A closed, watertight icosphere (shared vertices): the icosahedron subdivided
/// `subdivisions` times, its vertices pushed onto the sphere.
Scene icosphere(int subdivisions, Vec3 center = Vec3(0.0f), float radius = 1.0f);
/// A closed, watertight UV sphere (shared vertices, fans at the poles).
Scene uv_sphere(Vec3 center, float radius, int stacks, int slices);
/// A closed, watertight cube of n x n quads per face (shared vertices), spanning [lo, hi].
Scene subdivided_cube(int n, Vec3 lo, Vec3 hi);
/// `frame` plus primitives placed exactly on the given cell planes (per axis, strictly inside
/// the frame's bounds, so the bounds and hence the cells do not change): axis-aligned
/// triangles lying in a plane, triangles whose edges run along cell edges, spheres touching a
/// plane. Hit points then fall exactly on cell boundaries, where conservative binning matters.
/// The cell vertices and edge points used go to `targets`.
Scene with_geometry_on_planes(const Scene& frame, std::uint32_t seed, const std::vector<float> (&planes)[3],
                              std::vector<Vec3>& targets);

// ---- rays ----

/// Origins uniformly in [-0.5, 1.5]^3, uniform directions.
std::vector<Ray> random_rays(std::uint32_t seed, int count);
/// From outside the scene's bounds towards random points inside them.
std::vector<Ray> aimed_rays(const Scene& scene, std::uint32_t seed, int count);
/// From points in [lo, hi] (inside a closed mesh), uniform directions.
std::vector<Ray> rays_from_inside(std::uint32_t seed, int count, Vec3 lo, Vec3 hi);
/// Rays that stress a spatial structure: random origins inside and outside the bounds,
/// origins on the bounds' faces, axis-parallel and axis-plane-parallel directions, rays
/// through and from `corners` (cell vertices) and through mesh vertices and sphere centres,
/// finite tfar and positive tnear.
std::vector<Ray> adversarial_rays(const Scene& scene, std::uint32_t seed, const std::vector<Vec3>& corners,
                                  int random_count = 600);

}  // namespace lsb::testing
