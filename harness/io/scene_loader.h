#pragma once
/// Scene arguments (HARNESS.md, "Scenes") to finalized scenes with views and lights.
#include <string>

#include "harness/core/scene.h"

namespace lsb {

/// Loads `arg`: a manifest name (bunny, dragon, sphereflake, sponza, conference),
/// `sphereflake:L`, or a path to a .obj/.ply file, optionally .gz. Throws InputError.
Scene load_scene(const std::string& arg);

/// The folder of the bundled scenes: $LSB_SCENE_DIR, else the repository's scenes/.
std::string scene_dir();

}  // namespace lsb
