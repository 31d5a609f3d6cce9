#include "io/ply_reader.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include "core/error.h"
#include "io/ply_cursors.h"
#include "io/ply_header.h"

namespace lsb {

namespace {

using ply::AsciiCursor;
using ply::BinaryCursor;
using ply::ReadStatus;

/// Which part of the mesh a property feeds.
enum class Role { skip, x, y, z, face_indices };

int face_list_property(const PlyElement& face) {
    const int i = face.find_property("vertex_indices");
    return i >= 0 ? i : face.find_property("vertex_index");
}

/// Reads the body element by element in the header's order, keeping positions and faces.
template <class Cursor>
class PlyBodyReader {
public:
    PlyBodyReader(const PlyHeader& header, Cursor cursor, const std::string& file_name)
        : header_(header), cursor_(cursor), file_name_(file_name) {}

    IndexedMesh read() {
        vertex_count_ = header_.find_element("vertex")->count;
        for (const PlyElement& element : header_.elements) read_element(element);
        if (!cursor_.at_end())
            fail(cursor_.position() + ": more data after the last element than the header declares");
        return std::move(mesh_);
    }

private:
    static constexpr bool kAscii = std::is_same_v<Cursor, AsciiCursor>;

    [[noreturn]] void fail(const std::string& what) const { throw InputError(file_name_ + ": " + what); }

    std::string record_name() const {
        return element_->name + " record " + std::to_string(record_) + " of " + std::to_string(element_->count);
    }

    std::vector<Role> roles_of(const PlyElement& element) const {
        std::vector<Role> roles(element.properties.size(), Role::skip);
        if (element.name == "vertex") {
            const char* names[3] = {"x", "y", "z"};
            const Role axis_roles[3] = {Role::x, Role::y, Role::z};
            for (int a = 0; a < 3; ++a) {
                const int i = element.find_property(names[a]);
                if (i < 0) fail(std::string("PLY vertex element has no property '") + names[a] + "'");
                if (element.properties[i].is_list) fail(std::string("PLY vertex property '") + names[a] + "' is a list");
                roles[i] = axis_roles[a];
            }
        } else if (element.name == "face") {
            const int i = face_list_property(element);
            if (i < 0) fail("PLY face element has no 'vertex_indices' (or 'vertex_index') list");
            const PlyProperty& p = element.properties[i];
            if (!p.is_list || !ply_type_is_integer(p.type))
                fail("PLY face property '" + p.name + "' is not a list of integers");
            roles[i] = Role::face_indices;
        }
        return roles;
    }

    /// Refuses counts the remaining bytes cannot hold, before anything is allocated for them.
    void check_count_fits(const PlyElement& element, bool is_face) const {
        std::uint64_t min_record_bytes;
        if constexpr (kAscii) {
            // Each value takes a character and a separator; a face holds at least 3 indices.
            min_record_bytes = 2 * (element.min_ascii_record_values() + (is_face ? 3 : 0));
        } else {
            min_record_bytes = element.min_binary_record_bytes();
            if (is_face) min_record_bytes += 3 * ply_type_size(element.properties[face_list_property(element)].type);
        }
        // +1: the last value of an ASCII body may lack its separator.
        if (element.count > (cursor_.remaining() + 1) / min_record_bytes)
            fail("PLY header declares " + std::to_string(element.count) + " " + element.name +
                 " records, more than the " + std::to_string(cursor_.remaining()) + " bytes left can hold");
    }

    void read_element(const PlyElement& element) {
        if (element.count == 0) return;
        if (element.properties.empty()) {
            if (element.name == "vertex") fail("PLY vertex element has no properties");
            return;  // records of no bytes: nothing to skip
        }
        const std::vector<Role> roles = roles_of(element);
        const bool is_vertex = element.name == "vertex", is_face = element.name == "face";
        check_count_fits(element, is_face);
        if (is_vertex) mesh_.vertices.reserve(element.count);
        if (is_face) mesh_.indices.reserve(3 * element.count);
        element_ = &element;
        for (record_ = 0; record_ < element.count; ++record_) {
            if (!cursor_.begin_record()) truncated();
            double xyz[3] = {0, 0, 0};
            for (std::size_t k = 0; k < element.properties.size(); ++k)
                read_property(element.properties[k], roles[k], xyz);
            if (!cursor_.end_record())
                fail(cursor_.position() + ": " + record_name() + " has more values than the header declares");
            if (is_vertex) {
                const Vec3 v{float(xyz[0]), float(xyz[1]), float(xyz[2])};
                if (!is_finite(v)) fail("PLY vertex " + std::to_string(record_) + " has a NaN or infinite coordinate");
                mesh_.vertices.push_back(v);
            }
        }
    }

    [[noreturn]] void truncated() const {
        fail("PLY data ends inside " + record_name() + " (a truncated file, or a header that declares too much)");
    }

    double next(PlyType type) {
        double value = 0;
        switch (cursor_.read(type, value)) {
            case ReadStatus::ok: return value;
            case ReadStatus::end_of_data: truncated();
            case ReadStatus::end_of_record:
                fail(cursor_.position() + ": " + record_name() + " has fewer values than the header declares");
            case ReadStatus::bad_number: break;
        }
        fail(cursor_.position() + ": '" + cursor_.last_word() + "' is not a valid " + std::string(ply_type_name(type)) +
             " (" + record_name() + ")");
    }

    void read_property(const PlyProperty& p, Role role, double xyz[3]) {
        if (!p.is_list) {
            const double v = next(p.type);
            if (role == Role::skip) return;
            // nan, inf, or beyond float's range: not a coordinate (read strictly, as OBJ's are).
            if (!std::isfinite(float(v)))
                fail(cursor_.position() + ": " + (kAscii ? "'" + cursor_.last_word() + "'" : std::string("the value")) +
                     " is a NaN or infinite coordinate (" + p.name + " of " + record_name() + ")");
            xyz[role == Role::x ? 0 : (role == Role::y ? 1 : 2)] = v;
            return;
        }
        const double length = next(p.count_type);
        if (length < 0) fail(record_name() + " has a negative list length");
        const auto count = std::uint64_t(length);  // an integer: the header allows only integer count types
        if (role != Role::face_indices) {
            for (std::uint64_t i = 0; i < count; ++i) next(p.type);
            return;
        }
        if (count < 3)
            fail(cursor_.position() + ": PLY face " + std::to_string(record_) + " has " + std::to_string(count) +
                 " corners (at least 3 needed)");
        corners_.clear();
        for (std::uint64_t i = 0; i < count; ++i) {
            const double index = next(p.type);
            if (index < 0 || index >= double(vertex_count_))
                fail(cursor_.position() + ": PLY face " + std::to_string(record_) + " uses vertex " +
                     std::to_string(std::int64_t(index)) + " of " +
                     std::to_string(vertex_count_));
            corners_.push_back(std::uint32_t(index));
        }
        mesh_.add_polygon(corners_);
    }

    const PlyHeader& header_;
    Cursor cursor_;
    const std::string& file_name_;
    std::uint64_t vertex_count_ = 0;
    const PlyElement* element_ = nullptr;  ///< being read, for messages
    std::uint64_t record_ = 0;
    std::vector<std::uint32_t> corners_;
    IndexedMesh mesh_;
};

}  // namespace

IndexedMesh read_ply(std::string_view file, const std::string& file_name) {
    const PlyHeader header = parse_ply_header(file, file_name);
    const PlyElement* vertex = header.find_element("vertex");
    if (!vertex) throw InputError(file_name + ": PLY file has no vertex element");
    if (!header.find_element("face")) throw InputError(file_name + ": PLY file has no face element (a point cloud?)");
    if (vertex->count > std::numeric_limits<std::uint32_t>::max())
        throw InputError(file_name + ": PLY header declares " + std::to_string(vertex->count) +
                         " vertices, more than 32-bit indices can address");
    const std::string_view body = file.substr(header.body_offset);
    IndexedMesh mesh;
    if (header.format == PlyFormat::ascii) {
        const auto header_lines = std::uint64_t(std::count(file.begin(), file.begin() + header.body_offset, '\n'));
        mesh = PlyBodyReader<AsciiCursor>(header, AsciiCursor(body, header_lines + 1), file_name).read();
    } else {
        const bool big_endian = header.format == PlyFormat::binary_big_endian;
        mesh = PlyBodyReader<BinaryCursor>(header, BinaryCursor(body, big_endian), file_name).read();
    }
    if (mesh.indices.empty()) throw InputError(file_name + ": PLY file has no faces");
    return mesh;
}

}  // namespace lsb
