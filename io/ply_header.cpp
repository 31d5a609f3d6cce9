#include "io/ply_header.h"

#include <charconv>

#include "core/error.h"

namespace lsb {

namespace {

/// A word of the file, safe to quote in a one-line message: short, printable ASCII.
std::string quoted(std::string_view word) {
    std::string out(word.substr(0, 40));
    for (char& c : out)
        if (c < 0x20 || c > 0x7e) c = '?';
    return "'" + out + (word.size() > 40 ? "...'" : "'");
}

/// The whitespace-separated words of one header line.
std::vector<std::string_view> split_words(std::string_view line) {
    std::vector<std::string_view> words;
    std::size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
        const std::size_t start = i;
        while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
        if (i > start) words.push_back(line.substr(start, i - start));
    }
    return words;
}

PlyType parse_type(std::string_view word, const std::string& where) {
    const auto type = ply_type_from_name(word);
    if (!type) throw InputError(where + ": unknown property type " + quoted(word));
    return *type;
}

void add_property(PlyHeader& header, const std::vector<std::string_view>& words, const std::string& where) {
    if (header.elements.empty()) throw InputError(where + ": property before any element");
    PlyProperty p;
    if (words.size() >= 2 && words[1] == "list") {
        if (words.size() != 5) throw InputError(where + ": expected 'property list <count type> <item type> <name>'");
        p.is_list = true;
        p.count_type = parse_type(words[2], where);
        p.type = parse_type(words[3], where);
        p.name = words[4];
        if (!ply_type_is_integer(p.count_type))
            throw InputError(where + ": list count type " + quoted(words[2]) + " is not an integer type");
    } else {
        if (words.size() != 3) throw InputError(where + ": expected 'property <type> <name>'");
        p.type = parse_type(words[1], where);
        p.name = words[2];
    }
    PlyElement& element = header.elements.back();
    if (element.find_property(p.name) >= 0)
        throw InputError(where + ": property " + quoted(p.name) + " declared twice in element " + quoted(element.name));
    element.properties.push_back(std::move(p));
}

void add_element(PlyHeader& header, const std::vector<std::string_view>& words, const std::string& where) {
    if (words.size() != 3) throw InputError(where + ": expected 'element <name> <count>'");
    PlyElement e;
    e.name = words[1];
    const std::string_view count = words[2];
    const auto [end, ec] = std::from_chars(count.data(), count.data() + count.size(), e.count);
    if (ec != std::errc() || end != count.data() + count.size())
        throw InputError(where + ": element count " + quoted(count) + " is not a non-negative integer");
    if (header.find_element(e.name)) throw InputError(where + ": element " + quoted(e.name) + " declared twice");
    header.elements.push_back(std::move(e));
}

void set_format(PlyHeader& header, const std::vector<std::string_view>& words, const std::string& where) {
    if (words.size() != 3) throw InputError(where + ": expected 'format <ascii|binary_little_endian|binary_big_endian> 1.0'");
    if (words[1] == "ascii") header.format = PlyFormat::ascii;
    else if (words[1] == "binary_little_endian") header.format = PlyFormat::binary_little_endian;
    else if (words[1] == "binary_big_endian") header.format = PlyFormat::binary_big_endian;
    else throw InputError(where + ": unknown PLY format " + quoted(words[1]));
}

}  // namespace

std::size_t ply_type_size(PlyType type) {
    switch (type) {
        case PlyType::int8: case PlyType::uint8: return 1;
        case PlyType::int16: case PlyType::uint16: return 2;
        case PlyType::int32: case PlyType::uint32: case PlyType::float32: return 4;
        case PlyType::float64: return 8;
    }
    return 0;
}

std::string_view ply_type_name(PlyType type) {
    switch (type) {
        case PlyType::int8: return "char";
        case PlyType::uint8: return "uchar";
        case PlyType::int16: return "short";
        case PlyType::uint16: return "ushort";
        case PlyType::int32: return "int";
        case PlyType::uint32: return "uint";
        case PlyType::float32: return "float";
        case PlyType::float64: return "double";
    }
    return "?";
}

bool ply_type_is_integer(PlyType type) { return type != PlyType::float32 && type != PlyType::float64; }

std::optional<PlyType> ply_type_from_name(std::string_view name) {
    struct Alias { std::string_view name; PlyType type; };
    static constexpr Alias kAliases[] = {
        {"char", PlyType::int8},     {"int8", PlyType::int8},       {"uchar", PlyType::uint8},
        {"uint8", PlyType::uint8},   {"short", PlyType::int16},     {"int16", PlyType::int16},
        {"ushort", PlyType::uint16}, {"uint16", PlyType::uint16},   {"int", PlyType::int32},
        {"int32", PlyType::int32},   {"uint", PlyType::uint32},     {"uint32", PlyType::uint32},
        {"float", PlyType::float32}, {"float32", PlyType::float32}, {"double", PlyType::float64},
        {"float64", PlyType::float64},
    };
    for (const Alias& a : kAliases)
        if (a.name == name) return a.type;
    return std::nullopt;
}

int PlyElement::find_property(std::string_view wanted) const {
    for (std::size_t i = 0; i < properties.size(); ++i)
        if (properties[i].name == wanted) return int(i);
    return -1;
}

std::uint64_t PlyElement::min_binary_record_bytes() const {
    std::uint64_t bytes = 0;
    for (const PlyProperty& p : properties) bytes += ply_type_size(p.is_list ? p.count_type : p.type);
    return bytes;
}

std::uint64_t PlyElement::min_ascii_record_values() const { return properties.size(); }

const PlyElement* PlyHeader::find_element(std::string_view wanted) const {
    for (const PlyElement& e : elements)
        if (e.name == wanted) return &e;
    return nullptr;
}

PlyHeader parse_ply_header(std::string_view file, const std::string& file_name) {
    if (file.substr(0, 3) != "ply" || (file.size() > 3 && file[3] != '\n' && file[3] != '\r'))
        throw InputError(file_name + ": not a PLY file (it does not start with 'ply')");
    PlyHeader header;
    bool have_format = false;
    std::size_t pos = 0;
    for (int line_number = 1;; ++line_number) {
        const std::size_t newline = file.find('\n', pos);
        if (newline == std::string_view::npos)
            throw InputError(file_name + ": PLY header has no 'end_header' line");
        const std::vector<std::string_view> words = split_words(file.substr(pos, newline - pos));
        pos = newline + 1;
        const std::string where = file_name + ": PLY header line " + std::to_string(line_number);
        if (line_number == 1 || words.empty()) continue;  // "ply", blank lines
        const std::string_view keyword = words[0];
        if (keyword == "comment" || keyword == "obj_info") continue;
        if (keyword == "format") { set_format(header, words, where); have_format = true; }
        else if (keyword == "element") add_element(header, words, where);
        else if (keyword == "property") add_property(header, words, where);
        else if (keyword == "end_header") break;
        else throw InputError(where + ": unknown keyword " + quoted(keyword));
    }
    if (!have_format) throw InputError(file_name + ": PLY header has no 'format' line");
    header.body_offset = pos;
    return header;
}

}  // namespace lsb
