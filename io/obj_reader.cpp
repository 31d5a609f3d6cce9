#include "io/obj_reader.h"

#include <tiny_obj_loader.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string_view>
#include <vector>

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

/// tinyobjloader reads a word that is not a number (`nan`, `inf`, `abc`) as 0 and wraps a
/// face index beyond 32 bits into range, so a file would load as another scene: every `v`
/// coordinate and every `f` index is checked here first, strictly, naming line and token.
class ObjNumberCheck {
public:
    ObjNumberCheck(const std::string& file, const std::string& file_name) : file_(file), file_name_(file_name) {}

    void run() {
        // Lines end at \n, \r\n or a lone \r, as tinyobjloader reads them.
        std::size_t begin = 0;
        while (begin < file_.size()) {
            std::size_t end = file_.find_first_of("\r\n", begin);
            if (end == std::string::npos) end = file_.size();
            ++line_;
            check_line(std::string_view(file_).substr(begin, end - begin));
            begin = end + (end + 1 < file_.size() && file_[end] == '\r' && file_[end + 1] == '\n' ? 2 : 1);
        }
    }

private:
    static bool blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

    /// The words of a line up to a comment.
    static std::vector<std::string_view> words(std::string_view line) {
        std::vector<std::string_view> out;
        std::size_t i = 0;
        while (i < line.size()) {
            while (i < line.size() && blank(line[i])) ++i;
            if (i == line.size() || line[i] == '#') break;
            const std::size_t start = i;
            while (i < line.size() && !blank(line[i])) ++i;
            out.push_back(line.substr(start, i - start));
        }
        return out;
    }

    [[noreturn]] void fail(std::string_view token, const std::string& what) const {
        std::string shown(token.substr(0, 40));
        for (char& c : shown)
            if (c < 0x20 || c > 0x7e) c = '?';
        throw InputError(file_name_ + ": OBJ line " + std::to_string(line_) + ": '" + shown + "' " + what);
    }

    void check_line(std::string_view line) {
        const std::vector<std::string_view> w = words(line);
        if (w.empty()) return;
        if (w[0] == "v") {
            if (w.size() < 4) fail(line.substr(0, 60), "is a vertex with fewer than three coordinates");
            for (std::size_t k = 1; k < w.size(); ++k) check_coordinate(w[k]);
        } else if (w[0] == "f") {
            if (w.size() < 4) fail(line.substr(0, 60), "is a face of fewer than three vertices");
            for (std::size_t k = 1; k < w.size(); ++k) check_corner(w[k]);
        }
    }

    /// [+-] (digits [. digits] | . digits) [(e|E) [+-] digits], and finite as a float.
    void check_coordinate(std::string_view t) const {
        std::size_t i = 0;
        if (i < t.size() && (t[i] == '+' || t[i] == '-')) ++i;
        const std::size_t mantissa = i;
        std::size_t digits = 0;
        while (i < t.size() && std::isdigit(static_cast<unsigned char>(t[i]))) ++i, ++digits;
        if (i < t.size() && t[i] == '.') {
            ++i;
            while (i < t.size() && std::isdigit(static_cast<unsigned char>(t[i]))) ++i, ++digits;
        }
        bool negative_exponent = false;
        if (digits > 0 && i < t.size() && (t[i] == 'e' || t[i] == 'E')) {
            ++i;
            if (i < t.size() && (t[i] == '+' || t[i] == '-')) negative_exponent = t[i++] == '-';
            std::size_t exponent_digits = 0;
            while (i < t.size() && std::isdigit(static_cast<unsigned char>(t[i]))) ++i, ++exponent_digits;
            if (exponent_digits == 0) digits = 0;
        }
        if (digits == 0 || i != t.size()) fail(t, "is not a number (a vertex coordinate)");
        double value = 0;
        const auto [end, ec] = std::from_chars(t.data() + mantissa, t.data() + t.size(), value);
        (void)end;
        // Underflow reads as 0 (as tinyobjloader reads it); overflow, or beyond float's range, is
        // not a coordinate.
        const bool underflow = ec == std::errc::result_out_of_range && negative_exponent;
        if ((ec != std::errc() && !underflow) || !std::isfinite(float(value)))
            fail(t, "is not a finite float: a NaN or infinite coordinate");
    }

    /// v, v/vt, v//vn or v/vt/vn: non-zero integers (negative: relative) of at most 31 bits.
    void check_corner(std::string_view t) const {
        std::size_t start = 0;
        for (int part = 0; part < 3; ++part) {
            const std::size_t slash = t.find('/', start);
            const std::string_view index = t.substr(start, slash == std::string_view::npos ? std::string_view::npos : slash - start);
            if (!(part > 0 && index.empty())) check_index(t, index);
            if (slash == std::string_view::npos) return;
            start = slash + 1;
        }
        fail(t, "is not a face corner (v, v/vt, v//vn or v/vt/vn)");
    }

    void check_index(std::string_view corner, std::string_view index) const {
        const char* first = index.data() + (index.size() > 1 && index[0] == '+' ? 1 : 0);
        std::int64_t value = 0;
        const auto [end, ec] = std::from_chars(first, index.data() + index.size(), value);
        if (index.empty() || ec != std::errc() || end != index.data() + index.size())
            fail(corner, "is not a face index (an integer)");
        if (value == 0) fail(corner, "is face index 0 (OBJ indices start at 1; negative ones are relative)");
        if (value > std::numeric_limits<std::int32_t>::max() || value < -std::int64_t(std::numeric_limits<std::int32_t>::max()))
            fail(corner, "is a face index beyond 32 bits");
    }

    const std::string& file_;
    const std::string& file_name_;
    std::uint64_t line_ = 0;
};

}  // namespace

IndexedMesh read_obj(const std::string& file, const std::string& file_name) {
    tinyobj::ObjReaderConfig config;
    config.triangulate = false;  // fan-triangulated below, as SOURCES.md counts triangles
    config.vertex_color = false;
    refuse_overlong_exponents(file, file_name);
    ObjNumberCheck(file, file_name).run();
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
