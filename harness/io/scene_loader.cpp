// Placeholder until the loaders land.
#include "harness/io/scene_loader.h"
#include "harness/core/error.h"
namespace lsb {
Scene load_scene(const std::string& arg) { throw InputError("scene loading is not built yet: " + arg); }
std::string scene_dir() { return LSB_DEFAULT_SCENE_DIR; }
}
