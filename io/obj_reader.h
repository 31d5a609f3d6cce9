#pragma once
/// Wavefront OBJ through tinyobjloader, from memory: positions and faces only (normals,
/// texture coordinates and materials are ignored), polygons fan-triangulated.
#include <string>

#include "io/indexed_mesh.h"

namespace lsb {

/// Parses a whole OBJ file held in memory; `file_name` names it in error messages.
/// tinyobjloader is permissive, so faces and index ranges are checked here too.
IndexedMesh read_obj(const std::string& file, const std::string& file_name);

}  // namespace lsb
