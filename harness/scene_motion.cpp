#include "harness/scene_motion.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "core/error.h"
#include "core/overlap.h"

namespace lsb {

MotionKind motion_kind(const std::string& name) {
    for (int k = 0; k < 4; ++k)
        if (name == kMotionNames[k]) return MotionKind(k);
    throw InputError(fmt::format("--motion {} is not one of band, random, rotate, scale", name));
}

SceneMotion select_motion(const Scene& scene, double fraction, MotionKind kind) {
    if (!(fraction > 0.0 && fraction <= 1.0))
        throw InputError(fmt::format("--move {} must be a fraction of the primitives in (0, 1]", fraction));
    const std::uint32_t prims = scene.prim_count(), triangles = scene.triangle_count();
    if (prims == 0) throw InputError("scene '" + scene.name + "' has no primitive to move");

    SceneMotion m;
    m.kind = kind;
    const Vec3 extent = scene.bounds.extent();
    m.axis = extent.x >= extent.y && extent.x >= extent.z ? 0 : extent.y >= extent.z ? 1 : 2;
    m.offset = 0.01f * scene.bounds.diagonal();
    const float centre = 0.5f * (scene.bounds.lo[m.axis] + scene.bounds.hi[m.axis]);

    // Triangles per vertex (CSR), so that a moved vertex marks every triangle it deforms.
    std::vector<std::uint32_t> start(scene.vertices.size() + 1, 0), tris(scene.indices.size());
    for (const std::uint32_t v : scene.indices) ++start[v + 1];
    std::partial_sum(start.begin(), start.end(), start.begin());
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < scene.indices.size(); ++i) tris[fill[scene.indices[i]]++] = std::uint32_t(i / 3);

    // Elements nearest the plane first: vertices, then spheres (ids offset by the vertex count).
    const std::uint32_t nv = std::uint32_t(scene.vertices.size());
    std::vector<std::uint32_t> order(nv + scene.sphere_count());
    std::iota(order.begin(), order.end(), 0u);
    auto distance = [&](std::uint32_t e) {
        const Vec3 p = e < nv ? scene.vertices[e] : scene.spheres[e - nv].center;
        return std::abs(p[m.axis] - centre);
    };
    if (kind == MotionKind::random)  // a fixed seed: every run moves the same elements
        std::shuffle(order.begin(), order.end(), std::mt19937(1));
    else
        std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) { return distance(a) < distance(b); });

    const std::uint64_t wanted = std::max<std::uint64_t>(1, std::uint64_t(std::ceil(fraction * prims)));
    std::vector<std::uint8_t> moved(prims, 0);
    std::uint64_t affected = 0;
    for (const std::uint32_t e : order) {
        if (affected >= wanted) break;
        if (e < nv) {
            m.vertices.push_back(e);
            for (std::uint32_t k = start[e]; k < start[e + 1]; ++k)
                if (!moved[tris[k]]) moved[tris[k]] = 1, ++affected;
        } else {
            m.spheres.push_back(e - nv);
            moved[triangles + e - nv] = 1, ++affected;
        }
    }
    for (std::uint32_t p = 0; p < prims; ++p)
        if (moved[p]) m.prims.push_back(p);
    Aabb part = Aabb::empty();
    for (const std::uint32_t v : m.vertices) part.extend(scene.vertices[v]);
    for (const std::uint32_t sp : m.spheres) part.extend(scene.spheres[sp].center);
    if (!m.prims.empty()) m.centre = part.center();
    return m;
}

namespace {

/// Where `p` goes on an odd step (`forward`) or comes back on an even one.
Vec3 moved_point(const SceneMotion& m, Vec3 p, bool forward) {
    switch (m.kind) {
        case MotionKind::rotate: {  // in the plane of the longest axis and the next
            constexpr float kAngle = 5.0f * 3.14159265f / 180.0f;
            const float a = forward ? kAngle : -kAngle, c = std::cos(a), s = std::sin(a);
            const int a0 = m.axis, a1 = (m.axis + 1) % 3;
            const Vec3 d = p - m.centre;
            Vec3 r = d;
            r[a0] = c * d[a0] - s * d[a1];
            r[a1] = s * d[a0] + c * d[a1];
            return m.centre + r;
        }
        case MotionKind::scale: return m.centre + (p - m.centre) * (forward ? 1.1f : 1.0f / 1.1f);
        default: {
            p[m.axis] += forward ? m.offset : -m.offset;
            return p;
        }
    }
}

}  // namespace

Aabb motion_room(const Scene& scene, const SceneMotion& motion) {
    Aabb room = scene.bounds;
    if (motion.prims.empty()) return room;
    Scene moved = scene;
    apply_motion(moved, motion, 1);
    room.extend(moved.bounds);
    return enlarged(room, 0.01f * motion.offset);
}

void apply_motion(Scene& scene, const SceneMotion& motion, int step) {
    const bool forward = step % 2 == 1;
    for (const std::uint32_t v : motion.vertices) scene.vertices[v] = moved_point(motion, scene.vertices[v], forward);
    for (const std::uint32_t s : motion.spheres) {
        Sphere& sphere = scene.spheres[s];
        sphere.center = moved_point(motion, sphere.center, forward);
        if (motion.kind == MotionKind::scale) sphere.radius *= forward ? 1.1f : 1.0f / 1.1f;
    }
    scene.finalize();
}

}  // namespace lsb
