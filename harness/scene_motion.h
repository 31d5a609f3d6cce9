#pragma once
/// The moving part of a scene for `lsbench update`: the band of vertices (and sphere centres)
/// nearest the plane through the scene's centre across its longest axis, grown until a given
/// fraction of the primitives touches it, moved back and forth along that axis.
#include <cstdint>
#include <vector>

#include "core/scene.h"

namespace lsb {

struct SceneMotion {
    int axis = 0;                          ///< the scene's longest axis
    float offset = 0;                      ///< 1 % of the scene's diagonal
    std::vector<std::uint32_t> vertices;   ///< moved vertices
    std::vector<std::uint32_t> spheres;    ///< moved spheres (index into Scene::spheres)
    std::vector<std::uint32_t> prims;      ///< primitives that touch them, ascending
};

/// The band that makes at least `fraction` (in (0, 1]) of the primitives move. Throws
/// InputError for a fraction outside (0, 1] or a scene without primitives.
SceneMotion select_motion(const Scene& scene, double fraction);

/// A box every step of the motion stays inside: the scene's bounds reaching one offset (and a
/// hundredth, for the rounding of moved sphere bounds) further along the axis (BuildOptions::room).
Aabb motion_room(const Scene& scene, const SceneMotion& motion);

/// Step `step` (1, 2, ...) of the motion: odd steps move the band by +offset, even steps back;
/// the scene is finalized again.
void apply_motion(Scene& scene, const SceneMotion& motion, int step);

}  // namespace lsb
