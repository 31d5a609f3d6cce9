#include "io/scene_loader.h"

#include <charconv>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include "core/error.h"
#include "io/gzip_file.h"
#include "io/obj_reader.h"
#include "io/ply_reader.h"
#include "io/scene_manifest.h"
#include "io/sparse_scene.h"
#include "io/sphereflake.h"

namespace lsb {

namespace {

constexpr std::string_view kSphereflakePrefix = "sphereflake:";
constexpr std::string_view kSparsePrefix = "sparse:";

enum class MeshFormat { none, obj, ply };

MeshFormat format_of(const std::string& path) {
    for (const char* gz : {"", ".gz"}) {
        if (ends_with_ignoring_case(path, std::string(".obj") + gz)) return MeshFormat::obj;
        if (ends_with_ignoring_case(path, std::string(".ply") + gz)) return MeshFormat::ply;
    }
    return MeshFormat::none;
}

/// "scenes/bunny.ply.gz" -> "bunny".
std::string file_stem(const std::string& path) {
    std::filesystem::path p(path);
    if (ends_with_ignoring_case(path, ".gz")) p = p.stem();
    return p.stem().string();
}

std::string accepted_forms() {
    std::string names;
    for (const ManifestScene& s : scene_manifest()) names += (names.empty() ? "" : ", ") + std::string(s.name);
    return "a manifest scene (" + names + "), sphereflake:L with L = 0.." + std::to_string(kMaxSphereflakeLevel) +
           ", sparse:F with F in (0, 1], or a path to a .obj, .ply, .obj.gz or .ply.gz file";
}

/// Finalize's std::runtime_error becomes the user's InputError, with the file named.
void finalize_or_throw(Scene& scene, const std::string& source) {
    try {
        scene.finalize();
    } catch (const InputError&) {
        throw;
    } catch (const std::runtime_error& e) {
        throw InputError(source + ": " + e.what());
    }
}

void use_manifest_views(Scene& scene, const ManifestScene& entry) {
    scene.views.assign(entry.views.begin(), entry.views.end());
    scene.lights.assign(entry.lights.begin(), entry.lights.end());
}

Scene load_sphereflake(int level, const std::string& name) {
    Scene scene = make_sphereflake(level);
    scene.name = name;
    finalize_or_throw(scene, name);
    // Every level is the same object at another depth: the SPD camera and lights fit them all.
    use_manifest_views(scene, *find_manifest_scene("sphereflake"));
    return scene;
}

int parse_sphereflake_level(const std::string& arg) {
    const std::string_view digits = std::string_view(arg).substr(kSphereflakePrefix.size());
    int level = -1;
    const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), level);
    if (digits.empty() || ec != std::errc() || end != digits.data() + digits.size() || level < 0 ||
        level > kMaxSphereflakeLevel)
        throw InputError("scene '" + arg + "': the sphereflake level must be an integer from 0 to " +
                         std::to_string(kMaxSphereflakeLevel) + " (6 is the paper's 597,871 spheres)");
    return level;
}

Scene load_sparse(double fill, const std::string& name) {
    Scene scene = make_sparse_scene(fill, kSparseSceneSeed);  // with its views and lights
    scene.name = name;
    finalize_or_throw(scene, name);
    return scene;
}

/// A decimal in (0, 1], nothing before or after it: "0.25", "1", ".5"; not "1e-2", "nan", "+0.5".
double parse_sparse_fill(const std::string& arg) {
    const std::string_view digits = std::string_view(arg).substr(kSparsePrefix.size());
    double fill = 0.0;
    const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), fill, std::chars_format::fixed);
    if (digits.empty() || ec != std::errc() || end != digits.data() + digits.size() || !(fill > 0.0 && fill <= 1.0))
        throw InputError("scene '" + arg + "': the sparse fill must be a decimal in (0, 1], the fraction of the " +
                         std::to_string(kSparseBlockCount) + " blocks of the unit box that hold triangles");
    return fill;
}

}  // namespace

bool is_generated_scene(std::string_view arg) {
    return arg.starts_with(kSphereflakePrefix) || arg.starts_with(kSparsePrefix);
}

std::string scene_dir() {
    const char* env = std::getenv("LSB_SCENE_DIR");
    if (env && *env) return env;
    // An installed lsbench (PREFIX/bin) reads its installed copy, PREFIX/share/lsbench/scenes
    // (cmake/install.cmake), so that it does not depend on the source tree it was built from.
    std::error_code ec;
    const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    const std::filesystem::path installed = exe.parent_path().parent_path() / "share/lsbench/scenes";
    if (!ec && std::filesystem::is_directory(installed, ec)) return installed.string();
    return LSB_DEFAULT_SCENE_DIR;
}

Scene load_mesh_file(const std::string& path) {
    const MeshFormat format = format_of(path);
    if (format == MeshFormat::none)
        throw InputError(path + ": unsupported file type; scene files must end in .obj, .ply, .obj.gz or .ply.gz");
    const std::string bytes = read_scene_file(path);
    IndexedMesh mesh = format == MeshFormat::ply ? read_ply(bytes, path) : read_obj(bytes, path);
    Scene scene;
    scene.name = file_stem(path);
    scene.vertices = std::move(mesh.vertices);
    scene.indices = std::move(mesh.indices);
    finalize_or_throw(scene, path);
    return scene;
}

Scene load_scene(const std::string& arg) {
    if (const ManifestScene* entry = find_manifest_scene(arg)) {
        if (entry->sphereflake_level >= 0) return load_sphereflake(entry->sphereflake_level, std::string(entry->name));
        const std::string path = (std::filesystem::path(scene_dir()) / entry->file).string();
        if (!std::filesystem::exists(path))
            throw InputError("scene '" + arg + "': " + path + " not found (set LSB_SCENE_DIR to the folder of the scene files)");
        Scene scene = load_mesh_file(path);
        scene.name = entry->name;
        use_manifest_views(scene, *entry);
        return scene;
    }
    if (arg.starts_with(kSphereflakePrefix)) return load_sphereflake(parse_sphereflake_level(arg), arg);
    if (arg.starts_with(kSparsePrefix)) return load_sparse(parse_sparse_fill(arg), arg);
    if (format_of(arg) == MeshFormat::none)
        throw InputError("unknown scene '" + arg + "': expected " + accepted_forms());
    Scene scene = load_mesh_file(arg);
    scene.add_default_views_and_lights();
    return scene;
}

}  // namespace lsb
