#pragma once
/// The header of a PLY file: format, elements and their typed properties
/// (http://paulbourke.net/dataformats/ply/). The body is read by ply_reader.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace lsb {

enum class PlyFormat { ascii, binary_little_endian, binary_big_endian };

enum class PlyType : std::uint8_t { int8, uint8, int16, uint16, int32, uint32, float32, float64 };

/// Bytes of one value of `type` in a binary body.
std::size_t ply_type_size(PlyType type);
bool ply_type_is_integer(PlyType type);
/// The spec's name of the type ("uchar", "float", ...), for messages.
std::string_view ply_type_name(PlyType type);
/// Both the spec's names (char, uchar, ...) and the sized ones (int8, uint8, ...).
std::optional<PlyType> ply_type_from_name(std::string_view name);

struct PlyProperty {
    std::string name;
    PlyType type = PlyType::float32;  ///< of the value, or of the list items
    bool is_list = false;
    PlyType count_type = PlyType::uint8;  ///< lists only
};

struct PlyElement {
    std::string name;
    std::uint64_t count = 0;
    std::vector<PlyProperty> properties;

    /// Index of the property called `name`, or -1.
    int find_property(std::string_view name) const;
    /// Fewest bytes one record can take in a binary body (lists empty).
    std::uint64_t min_binary_record_bytes() const;
    /// Fewest whitespace-separated numbers one record holds in an ASCII body.
    std::uint64_t min_ascii_record_values() const;
};

struct PlyHeader {
    PlyFormat format = PlyFormat::ascii;
    std::vector<PlyElement> elements;
    std::size_t body_offset = 0;  ///< first byte after the "end_header" line

    const PlyElement* find_element(std::string_view name) const;
};

/// Parses the header at the start of `file`; throws InputError naming `file_name`.
PlyHeader parse_ply_header(std::string_view file, const std::string& file_name);

}  // namespace lsb
