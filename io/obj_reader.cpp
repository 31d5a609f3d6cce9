#include "io/obj_reader.h"

#include <tiny_obj_loader.h>

#include <algorithm>
#include <limits>

#include "core/error.h"

namespace lsb {

namespace {

/// tinyobjloader's messages span lines; the first one says what went wrong.
std::string first_line(const std::string& message) {
    const std::size_t end = message.find_first_of("\r\n");
    return message.substr(0, end);
}

/// tinyobjloader's number parser overflows a signed int (undefined behaviour) on exponents
/// of 2147483648 and up, and silently reads other over-long exponents as 0: refuse any
/// exponent of more than 9 significant digits before it sees one (found by tests/fuzz).
void refuse_overlong_exponents(const std::string& file, const std::string& file_name) {
    for (std::size_t i = 1; i < file.size(); ++i) {
        const char c = file[i], before = file[i - 1];
        if ((c != 'e' && c != 'E') || !((before >= '0' && before <= '9') || before == '.')) continue;
        std::size_t j = i + 1;
        if (j < file.size() && (file[j] == '+' || file[j] == '-')) ++j;
        while (j < file.size() && file[j] == '0') ++j;
        std::size_t digits = 0;
        while (j + digits < file.size() && file[j + digits] >= '0' && file[j + digits] <= '9') ++digits;
        if (digits > 9)
            throw InputError(file_name + ": OBJ line " + std::to_string(1 + std::count(file.begin(), file.begin() + i, '\n')) +
                             " has a number with an exponent of more than 9 digits");
    }
}

}  // namespace

IndexedMesh read_obj(const std::string& file, const std::string& file_name) {
    tinyobj::ObjReaderConfig config;
    config.triangulate = false;  // fan-triangulated below, as SOURCES.md counts triangles
    config.vertex_color = false;
    refuse_overlong_exponents(file, file_name);
    tinyobj::ObjReader reader;
    if (!reader.ParseFromString(file, std::string(), config))
        throw InputError(file_name + ": invalid OBJ file (" + first_line(reader.Error()) + ")");

    const std::vector<tinyobj::real_t>& positions = reader.GetAttrib().vertices;
    const std::size_t vertex_count = positions.size() / 3;
    if (vertex_count > std::numeric_limits<std::uint32_t>::max())
        throw InputError(file_name + ": more vertices than 32-bit indices can address");
    IndexedMesh mesh;
    mesh.vertices.reserve(vertex_count);
    for (std::size_t i = 0; i < vertex_count; ++i) {
        const Vec3 v{float(positions[3 * i]), float(positions[3 * i + 1]), float(positions[3 * i + 2])};
        if (!is_finite(v)) throw InputError(file_name + ": OBJ vertex " + std::to_string(i + 1) + " has a NaN or infinite coordinate");
        mesh.vertices.push_back(v);
    }

    std::vector<std::uint32_t> corners;
    for (const tinyobj::shape_t& shape : reader.GetShapes()) {
        const std::vector<tinyobj::index_t>& indices = shape.mesh.indices;
        std::size_t next = 0;
        for (std::size_t f = 0; f < shape.mesh.num_face_vertices.size(); ++f) {
            const std::size_t n = shape.mesh.num_face_vertices[f];
            if (next + n > indices.size()) throw InputError(file_name + ": OBJ face list is inconsistent");
            corners.clear();
            for (std::size_t k = 0; k < n; ++k) {
                const int index = indices[next + k].vertex_index;
                // tinyobjloader resolves relative (negative) indices but only warns when out of range.
                if (index < 0 || std::size_t(index) >= vertex_count)
                    throw InputError(file_name + ": OBJ face " + std::to_string(f + 1) + " of shape '" + shape.name +
                                     "' uses vertex " + std::to_string(std::int64_t(index) + 1) + " of " +
                                     std::to_string(vertex_count) + " (1-based, relative indices resolved)");
                corners.push_back(std::uint32_t(index));
            }
            next += n;
            mesh.add_polygon(corners);
        }
    }
    if (mesh.indices.empty()) throw InputError(file_name + ": OBJ file has no faces");
    return mesh;
}

}  // namespace lsb
