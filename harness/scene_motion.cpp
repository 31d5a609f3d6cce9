#include "harness/scene_motion.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/error.h"

namespace lsb {

SceneMotion select_motion(const Scene& scene, double fraction) {
    if (!(fraction > 0.0 && fraction <= 1.0))
        throw InputError(fmt::format("--move {} must be a fraction of the primitives in (0, 1]", fraction));
    const std::uint32_t prims = scene.prim_count(), triangles = scene.triangle_count();
    if (prims == 0) throw InputError("scene '" + scene.name + "' has no primitive to move");

    SceneMotion m;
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
    return m;
}

Aabb motion_room(const Scene& scene, const SceneMotion& motion) {
    Aabb room = scene.bounds;
    if (!motion.prims.empty()) room.hi[motion.axis] += 1.01f * motion.offset;
    return room;
}

void apply_motion(Scene& scene, const SceneMotion& motion, int step) {
    const float delta = step % 2 == 1 ? motion.offset : -motion.offset;
    for (const std::uint32_t v : motion.vertices) scene.vertices[v][motion.axis] += delta;
    for (const std::uint32_t s : motion.spheres) scene.spheres[s].center[motion.axis] += delta;
    scene.finalize();
}

}  // namespace lsb
