#pragma once
/// The moving part of a scene for `lsbench update`: the band of vertices (and sphere centres)
/// nearest the plane through the scene's centre across its longest axis, grown until a given
/// fraction of the primitives touches it, or as many vertices and spheres chosen at random;
/// moved back and forth along that axis, or rotated about or scaled from its centre and back.
#include <cstdint>
#include <string>
#include <vector>

#include "core/scene.h"

namespace lsb {

/// How the moved part moves on odd steps (even steps undo it): `band` and `random` translate
/// by 1 % of the diagonal along the longest axis (the band nearest the middle, or elements
/// chosen at random), `rotate` turns the band by 5 degrees about its centre in the plane of the
/// longest axis and the next, `scale` scales it by 1.1 from its centre (sphere radii too).
enum class MotionKind { band, random, rotate, scale };
inline constexpr const char* kMotionNames[] = {"band", "random", "rotate", "scale"};

struct SceneMotion {
    MotionKind kind = MotionKind::band;
    Vec3 centre{0.0f};                     ///< of the moved elements, for rotate and scale
    int axis = 0;                          ///< the scene's longest axis
    float offset = 0;                      ///< 1 % of the scene's diagonal
    std::vector<std::uint32_t> vertices;   ///< moved vertices
    std::vector<std::uint32_t> spheres;    ///< moved spheres (index into Scene::spheres)
    std::vector<std::uint32_t> prims;      ///< primitives that touch them, ascending
};

/// The band (or random choice) that makes at least `fraction` (in (0, 1]) of the primitives
/// move. Throws InputError for a fraction outside (0, 1] or a scene without primitives.
SceneMotion select_motion(const Scene& scene, double fraction, MotionKind kind = MotionKind::band);
/// The kind named `name` (kMotionNames); InputError naming the accepted ones otherwise.
MotionKind motion_kind(const std::string& name);

/// A box every step of the motion stays inside (BuildOptions::room): the scene's bounds and the
/// moved part's bounds after an odd step, enlarged by a hundredth of the offset for rounding.
Aabb motion_room(const Scene& scene, const SceneMotion& motion);

/// Step `step` (1, 2, ...) of the motion: odd steps move the band by +offset, even steps back;
/// the scene is finalized again.
void apply_motion(Scene& scene, const SceneMotion& motion, int step);

}  // namespace lsb
