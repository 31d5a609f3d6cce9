#pragma once
/// Scene arguments (HARNESS.md, "Scenes") to finalized scenes with views and lights.
#include <string>
#include <string_view>

#include "core/scene.h"

namespace lsb {

/// Loads `arg`: a manifest name (bunny, dragon, sphereflake, sponza, conference),
/// `sphereflake:L` (L = 0..7), `sparse:F` (F in (0, 1], io/sparse_scene.h, seed 1), or a path
/// to a .obj/.ply file, optionally .gz. Throws InputError. Manifest scenes and every
/// `sphereflake:L` get the manifest's views and lights, `sparse:F` its own; any other file
/// gets Scene::add_default_views_and_lights().
Scene load_scene(const std::string& arg);

/// True for the generated scenes' forms, `sphereflake:...` and `sparse:...` (valid or not):
/// arguments that name no file, whatever characters they hold.
bool is_generated_scene(std::string_view arg);

/// Loads one .obj, .ply, .obj.gz or .ply.gz file as a finalized scene named after the file's
/// stem, without views or lights. Throws InputError naming the file.
Scene load_mesh_file(const std::string& path);

/// The folder of the bundled scenes: $LSB_SCENE_DIR, else for an installed program (PREFIX/bin)
/// the installed copy (PREFIX/share/lsbench/scenes), else the repository's scenes/.
std::string scene_dir();

}  // namespace lsb
