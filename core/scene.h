#pragma once
/// A scene: triangles and spheres in one primitive-id space (triangles first), plus the
/// views and point lights of the workload. Plain data; loaders fill it, finalize() derives.
#include <cstdint>
#include <string>
#include <vector>

#include "core/aabb.h"
#include "core/camera.h"
#include "core/far_ray.h"
#include "core/sphere.h"
#include "core/triangle.h"

namespace lsb {

struct Scene {
    std::string name;                 ///< manifest name, or the file name
    std::vector<Vec3> vertices;
    std::vector<std::uint32_t> indices;  ///< three per triangle
    std::vector<Sphere> spheres;
    std::vector<Camera> views;
    std::vector<Vec3> lights;

    // Derived by finalize():
    std::vector<Triangle> triangles;        ///< vertex positions per triangle
    std::vector<std::uint8_t> degenerate;   ///< 1 for a zero-area triangle (never hit)
    Aabb bounds;
    std::uint64_t hash = 0;                 ///< of the geometry; batch files carry it
    FarRays far_rays;                       ///< which ray origins are far (core/far_ray.h)

    std::uint32_t triangle_count() const { return std::uint32_t(indices.size() / 3); }
    std::uint32_t sphere_count() const { return std::uint32_t(spheres.size()); }
    std::uint32_t prim_count() const { return triangle_count() + sphere_count(); }
    bool is_sphere(std::uint32_t prim) const { return prim >= triangle_count(); }
    const Sphere& sphere(std::uint32_t prim) const { return spheres[prim - triangle_count()]; }
    Aabb prim_bounds(std::uint32_t prim) const;

    /// Checks indices and coordinates, the supported range included (core/float_range.h;
    /// throws std::runtime_error with a clear message), fills the derived fields and the hash.
    void finalize();
    /// Default camera views and lights that frame the bounds (for scenes not in the manifest).
    void add_default_views_and_lights();

private:
    void check_range() const;
};

/// FNV-1a, 64 bit: the scene hash and batch checks.
std::uint64_t fnv1a64(const void* data, std::size_t bytes, std::uint64_t seed = 0xcbf29ce484222325ull);

}  // namespace lsb
