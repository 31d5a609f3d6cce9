#pragma once
/// What the file readers produce: positions and triangle indices, before a Scene is made.
#include <cstdint>
#include <span>
#include <vector>

#include "core/vec.h"

namespace lsb {

struct IndexedMesh {
    std::vector<Vec3> vertices;
    std::vector<std::uint32_t> indices;  ///< three per triangle

    std::size_t triangle_count() const { return indices.size() / 3; }

    /// Fan-triangulates a convex polygon (v0 v1 v2), (v0 v2 v3), ...: the triangulation the
    /// triangle counts of scenes/SOURCES.md assume. Fewer than 3 corners add nothing.
    void add_polygon(std::span<const std::uint32_t> corners) {
        for (std::size_t i = 2; i < corners.size(); ++i) {
            indices.push_back(corners[0]);
            indices.push_back(corners[i - 1]);
            indices.push_back(corners[i]);
        }
    }
};

}  // namespace lsb
