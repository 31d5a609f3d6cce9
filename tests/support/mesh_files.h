#pragma once
// Small valid scene files the tests write and the defects they derive from them: a rich ASCII
// and binary PLY (extra properties, lists, a quad and a triangle), a plain PLY and an OBJ.
#include <string>

#include "core/scene.h"

namespace lsb::testing {

/// A quad and a triangle over five vertices, with extra vertex, face and element properties to
/// skip; loads as vertices (0,0,0) (1,0,0) (1,1,0) (0,1,0) (0.5,0.5,1.25).
extern const char* const kRichAsciiPly;
/// The same mesh as binary PLY (doubles, a short, a list and a uint between the coordinates).
std::string rich_binary_ply(bool big_endian);

/// A quad and a triangle over five vertices, nothing else, ASCII.
extern const char* const kPlainPly;
/// kPlainPly as binary little-endian PLY with float coordinates; the first x is `first_x`.
std::string plain_binary_ply(float first_x = 0.0f);

/// A quad over four vertices.
extern const char* const kQuadObj;

/// The mesh of kRichAsciiPly, rich_binary_ply and kPlainPly, loaded: its five vertices and the
/// quad fanned from its first corner, then the triangle.
void expect_quad_and_triangle(const Scene& scene);

/// `s` with the first `from` replaced by `to`; a test failure when `from` is not in `s`.
std::string replaced(std::string s, const std::string& from, const std::string& to);

}  // namespace lsb::testing
