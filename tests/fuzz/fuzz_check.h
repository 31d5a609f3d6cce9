#pragma once
/// What every fuzz target shares: a parser may accept its input or refuse it with InputError;
/// anything else it does (another exception, a result that breaks its own contract) is a bug,
/// reported here and turned into a crash so that libFuzzer keeps the input.
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "core/float_range.h"
#include "core/scene.h"
#include "io/indexed_mesh.h"

namespace lsb::fuzz {

[[noreturn]] inline void fail(const char* target, const char* what) {
    std::fprintf(stderr, "%s: %s\n", target, what);
    std::abort();
}

/// A mesh a reader accepted must be one Scene::finalize accepts too: whole triangles, indices
/// in range, finite positions, at least one face (both readers refuse a file without faces).
/// The one refusal left to finalize is the supported range (core/float_range.h), a property of
/// the whole scene that the loader reports as InputError: allowed only when the box is outside.
inline void check_accepted_mesh(const char* target, IndexedMesh mesh) {
    if (mesh.indices.empty() || mesh.indices.size() % 3 != 0) fail(target, "accepted a mesh without whole triangles");
    for (std::uint32_t i : mesh.indices)
        if (i >= mesh.vertices.size()) fail(target, "accepted a face index out of range");
    for (const Vec3& v : mesh.vertices)
        if (!is_finite(v)) fail(target, "accepted a NaN or infinite coordinate");
    Scene scene;
    scene.name = "fuzz";
    scene.vertices = std::move(mesh.vertices);
    scene.indices = std::move(mesh.indices);
    Aabb used = Aabb::empty();
    for (std::uint32_t i : scene.indices) used.extend(scene.vertices[i]);
    if (!scene_box_in_range(used)) {
        try {
            scene.finalize();
        } catch (const std::runtime_error&) {
            return;
        }
        fail(target, "finalize accepted a scene outside the supported range");
    }
    scene.finalize();  // throws (uncaught: a crash) only if the checks above missed something
}

}  // namespace lsb::fuzz
