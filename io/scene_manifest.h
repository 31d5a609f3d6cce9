#pragma once
/// The project's scene manifest: the five scenes of the paper's Table 1, each with three
/// camera views (the paper averages "different camera angles", section 5) and three point
/// lights. Up is +Y for the meshes and +Z for the sphereflake, as in their sources.
#include <array>
#include <span>
#include <string_view>

#include "core/camera.h"

namespace lsb {

struct ManifestScene {
    std::string_view name;
    std::string_view file;  ///< in scene_dir(); empty for the procedural sphereflake
    int sphereflake_level;  ///< the procedural scene's recursion level; -1 for a file
    /// Architecture seen from inside the room (every pixel sees a wall), rather than an
    /// object framed against the background.
    bool interior;
    std::array<Camera, 3> views;
    std::array<Vec3, 3> lights;
};

/// Every scene of the manifest, in the order of the paper's Table 1.
std::span<const ManifestScene> scene_manifest();

/// The entry called `name`, or nullptr.
const ManifestScene* find_manifest_scene(std::string_view name);

}  // namespace lsb
