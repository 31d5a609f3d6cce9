#pragma once
/// Eric Haines' SPD `balls` database ("sphereflake"), generated as src/balls.c of SPD 3.14
/// does (scenes/SOURCES.md, "SPHEREFLAKE"): every sphere spawns 9 children of 1/3 its radius.
#include <array>
#include <cstdint>

#include "core/camera.h"
#include "core/scene.h"

namespace lsb {

/// Recursion levels `sphereflake:L` accepts; level 7 is 5.4M spheres, 8 would be 48M.
inline constexpr int kMaxSphereflakeLevel = 7;

/// Spheres of a sphereflake of recursion `level`: the sum of 9^n for n = 0..level.
std::uint64_t sphereflake_sphere_count(int level);

/// The spheres (depth-first, each before its children) and the floor square at z = -0.5 as
/// 2 triangles; no views or lights, not finalized. Level must be in [0, kMaxSphereflakeLevel].
Scene make_sphereflake(int level);

/// The SPD camera: from (2.1, 1.3, 1.7) at the origin, up +Z, 45 degrees.
Camera spd_sphereflake_camera();

/// The three SPD point lights.
std::array<Vec3, 3> spd_sphereflake_lights();

}  // namespace lsb
