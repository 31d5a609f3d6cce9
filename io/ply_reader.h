#pragma once
/// Own PLY reader (ASCII and binary, both byte orders): vertex x, y, z (any scalar type) and
/// the face lists `vertex_indices` (or `vertex_index`), fan-triangulated; every other element
/// and property is skipped by its declared type. ASCII records are one per line. Every count in the header is checked against the bytes present before
/// anything is allocated, so a lying or truncated file is an InputError, never a crash.
#include <string>
#include <string_view>

#include "io/indexed_mesh.h"

namespace lsb {

/// Parses a whole PLY file held in memory; `file_name` names it in error messages.
IndexedMesh read_ply(std::string_view file, const std::string& file_name);

}  // namespace lsb
