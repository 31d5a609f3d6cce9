#include "core/scene.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "core/float_range.h"

namespace lsb {

std::uint64_t fnv1a64(const void* data, std::size_t bytes, std::uint64_t seed) {
    const auto* p = static_cast<const unsigned char*>(data);
    std::uint64_t h = seed;
    for (std::size_t i = 0; i < bytes; ++i) {
        h ^= p[i];
        h *= 0x100000001b3ull;
    }
    return h;
}

Aabb Scene::prim_bounds(std::uint32_t prim) const {
    if (prim < triangle_count()) {
        const Triangle& t = triangles[prim];
        Aabb b;
        b.extend(t.a);
        b.extend(t.b);
        b.extend(t.c);
        return b;
    }
    return sphere_bounds(sphere(prim));
}

namespace {
std::string fmt_float(float x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", double(x));
    return buf;
}
}  // namespace

static bool zero_area(Vec3 a, Vec3 b, Vec3 c) {
    // Exactly zero area, decided in double so that float rounding cannot hide it.
    const double ux = double(b.x) - a.x, uy = double(b.y) - a.y, uz = double(b.z) - a.z;
    const double vx = double(c.x) - a.x, vy = double(c.y) - a.y, vz = double(c.z) - a.z;
    return uy * vz - uz * vy == 0.0 && uz * vx - ux * vz == 0.0 && ux * vy - uy * vx == 0.0;
}

void Scene::finalize() {
    if (indices.size() % 3 != 0) throw std::runtime_error("scene '" + name + "': index count is not a multiple of 3");
    for (std::size_t i = 0; i < vertices.size(); ++i)
        if (!is_finite(vertices[i]))
            throw std::runtime_error("scene '" + name + "': vertex " + std::to_string(i) + " has a NaN or Inf coordinate");
    for (std::size_t i = 0; i < indices.size(); ++i)
        if (indices[i] >= vertices.size())
            throw std::runtime_error("scene '" + name + "': face " + std::to_string(i / 3) + " uses vertex " +
                                     std::to_string(indices[i]) + " of " + std::to_string(vertices.size()));
    for (std::size_t i = 0; i < spheres.size(); ++i)
        if (!is_finite(spheres[i].center) || !std::isfinite(spheres[i].radius) || !(spheres[i].radius > 0.0f))
            throw std::runtime_error("scene '" + name + "': sphere " + std::to_string(i) + " is not finite with a positive radius");
    if (std::uint64_t(triangle_count()) + spheres.size() >= kNoHit)
        throw std::runtime_error("scene '" + name + "': too many primitives");

    const std::uint32_t nt = triangle_count();
    triangles.resize(nt);
    degenerate.assign(nt, 0);
    bounds = Aabb::empty();
    for (std::uint32_t i = 0; i < nt; ++i) {
        Triangle& t = triangles[i];
        t = {vertices[indices[3 * i]], vertices[indices[3 * i + 1]], vertices[indices[3 * i + 2]]};
        degenerate[i] = zero_area(t.a, t.b, t.c) ? 1 : 0;
        bounds.extend(prim_bounds(i));
    }
    for (const Sphere& s : spheres) bounds.extend(sphere_bounds(s));
    check_range();
    far_rays = FarRays(bounds);

    hash = fnv1a64(triangles.data(), triangles.size() * sizeof(Triangle));
    hash = fnv1a64(spheres.data(), spheres.size() * sizeof(Sphere), hash);
}

void Scene::check_range() const {
    if (scene_box_in_range(bounds)) return;
    auto g = [](float x) { return fmt_float(x); };
    auto outside = [](Vec3 p) { return !(max_component(abs(p)) <= kMaxSceneCoordinate); };
    std::string what;
    for (std::size_t k = 0; k < indices.size() && what.empty(); ++k) {
        const Vec3 v = vertices[indices[k]];
        if (outside(v))
            what = "vertex " + std::to_string(indices[k]) + " (of face " + std::to_string(k / 3) + ") at (" + g(v.x) +
                   ", " + g(v.y) + ", " + g(v.z) + ")";
    }
    for (std::size_t i = 0; i < spheres.size() && what.empty(); ++i) {
        const Aabb b = sphere_bounds(spheres[i]);
        if (outside(b.lo) || outside(b.hi)) what = "sphere " + std::to_string(i) + " of radius " + g(spheres[i].radius);
    }
    if (what.empty()) what = "its largest extent " + g(max_component(bounds.extent()));
    throw std::runtime_error("scene '" + name + "': " + what + " is outside the supported range (" + scene_range_text() +
                             ")");
}

void Scene::add_default_views_and_lights() {
    views.clear();
    lights.clear();
    if (bounds.is_empty()) {
        views.push_back({Vec3(0, 0, 5), Vec3(0), Vec3(0, 1, 0), 45.0f});
        lights = {Vec3(5, 5, 5), Vec3(-5, 5, 5), Vec3(0, -5, 5)};
        return;
    }
    const Vec3 c = bounds.center();
    // A point (nothing to hit) still gets a camera its float coordinates can tell from it.
    const float diagonal = bounds.diagonal();
    const float r = diagonal > 0.0f ? 0.5f * diagonal : std::max(1e-6f, 1e-3f * max_component(abs(c)));
    const float dist = r / std::sin(22.5f * 3.14159265f / 180.0f) * 1.05f;  // frame the bounding sphere
    const Vec3 dirs[3] = {normalize(Vec3(0.3f, 0.25f, 1.0f)), normalize(Vec3(-1.0f, 0.4f, 0.35f)),
                          normalize(Vec3(0.7f, 0.8f, -0.6f))};
    for (const Vec3& d : dirs) views.push_back({c + d * dist, c, Vec3(0, 1, 0), 45.0f});
    lights = {c + Vec3(2.0f, 3.0f, 2.5f) * r, c + Vec3(-3.0f, 2.0f, 1.0f) * r, c + Vec3(0.5f, 4.0f, -3.0f) * r};
}

}  // namespace lsb
