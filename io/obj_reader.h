#pragma once
/// Wavefront OBJ through tinyobjloader, from memory: positions and faces only (normals,
/// texture coordinates and materials are ignored), polygons fan-triangulated.
#include <string>

#include "io/indexed_mesh.h"

namespace lsb {

/// Parses a whole OBJ file held in memory; `file_name` names it in error messages.
/// tinyobjloader is permissive, so every `v` coordinate and `f` index is checked strictly
/// first (a finite float; a non-zero 32-bit integer; at least three corners), naming the
/// line and token, and index ranges after it.
IndexedMesh read_obj(const std::string& file, const std::string& file_name);

}  // namespace lsb
