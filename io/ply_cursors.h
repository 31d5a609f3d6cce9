#pragma once
/// The two ways through a PLY body, behind one interface for ply_reader's element loop:
/// record by record, value by value, every read checked against the end of the data.
#include <algorithm>
#include <bit>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>

#include "io/ply_header.h"

namespace lsb::ply {

enum class ReadStatus { ok, end_of_record, end_of_data, bad_number };

/// Binary bodies: values back to back, in the file's byte order.
class BinaryCursor {
public:
    BinaryCursor(std::string_view body, bool big_endian)
        : begin_(body.data()), p_(body.data()), end_(body.data() + body.size()),
          swap_(big_endian != (std::endian::native == std::endian::big)) {}

    std::size_t remaining() const { return std::size_t(end_ - p_); }
    bool at_end() const { return p_ == end_; }
    bool begin_record() const { return true; }
    bool end_record() const { return true; }
    std::string position() const { return "byte " + std::to_string(p_ - begin_) + " of the body"; }
    std::string last_word() const { return {}; }

    ReadStatus read(PlyType type, double& value) {
        switch (type) {
            case PlyType::int8: return take<std::int8_t>(value);
            case PlyType::uint8: return take<std::uint8_t>(value);
            case PlyType::int16: return take<std::int16_t>(value);
            case PlyType::uint16: return take<std::uint16_t>(value);
            case PlyType::int32: return take<std::int32_t>(value);
            case PlyType::uint32: return take<std::uint32_t>(value);
            case PlyType::float32: return take<float>(value);
            case PlyType::float64: return take<double>(value);
        }
        return ReadStatus::bad_number;
    }

private:
    template <class T>
    ReadStatus take(double& value) {
        if (remaining() < sizeof(T)) return ReadStatus::end_of_data;
        unsigned char bytes[sizeof(T)];
        std::memcpy(bytes, p_, sizeof(T));
        if (swap_) std::reverse(bytes, bytes + sizeof(T));
        T v;
        std::memcpy(&v, bytes, sizeof(T));
        value = double(v);
        p_ += sizeof(T);
        return ReadStatus::ok;
    }

    const char* begin_;
    const char* p_;
    const char* end_;
    bool swap_;
};

/// ASCII bodies: one record per line, values separated by blanks, parsed with from_chars
/// straight from the buffer (no copies, no iostreams).
class AsciiCursor {
public:
    AsciiCursor(std::string_view body, std::uint64_t first_line)
        : p_(body.data()), end_(body.data() + body.size()), line_(first_line) {}

    std::size_t remaining() const { return std::size_t(end_ - p_); }
    bool at_end() {
        skip_blank_lines();
        return p_ == end_;
    }
    /// Moves to the next non-blank line; false at the end of the data.
    bool begin_record() {
        skip_blank_lines();
        return p_ != end_;
    }
    /// True when nothing but blanks is left on the record's line.
    bool end_record() {
        skip_blanks();
        return p_ == end_ || *p_ == '\n';
    }
    std::string position() const { return "line " + std::to_string(line_); }
    /// The word the last read looked at, shortened and made printable for a message.
    std::string last_word() const {
        std::string out(word_.substr(0, 40));
        for (char& c : out)
            if (c < 0x20 || c > 0x7e) c = '?';
        return out;
    }

    ReadStatus read(PlyType type, double& value) {
        skip_blanks();
        if (p_ == end_) return ReadStatus::end_of_data;
        if (*p_ == '\n') return ReadStatus::end_of_record;
        const char* start = p_;
        while (p_ != end_ && !is_blank(*p_) && *p_ != '\n') ++p_;
        word_ = std::string_view(start, std::size_t(p_ - start));
        const char* first = start;
        if (*first == '+' && p_ - first > 1) ++first;  // from_chars refuses a leading '+'
        std::from_chars_result r{};
        if (type == PlyType::float32) {
            float f = 0;
            r = std::from_chars(first, p_, f);
            value = f;
        } else if (type == PlyType::float64) {
            r = std::from_chars(first, p_, value);
        } else {
            std::int64_t i = 0;
            r = std::from_chars(first, p_, i);
            value = double(i);
            if (r.ec == std::errc() && !fits(i, type)) r.ec = std::errc::result_out_of_range;
        }
        return r.ec == std::errc() && r.ptr == p_ ? ReadStatus::ok : ReadStatus::bad_number;
    }

private:
    static bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }
    void skip_blanks() {
        while (p_ != end_ && is_blank(*p_)) ++p_;
    }
    void skip_blank_lines() {
        for (;;) {
            skip_blanks();
            if (p_ == end_ || *p_ != '\n') return;
            ++p_;
            ++line_;
        }
    }
    static bool fits(std::int64_t v, PlyType type) {
        switch (type) {
            case PlyType::int8: return v >= -128 && v <= 127;
            case PlyType::uint8: return v >= 0 && v <= 255;
            case PlyType::int16: return v >= -32768 && v <= 32767;
            case PlyType::uint16: return v >= 0 && v <= 65535;
            case PlyType::int32:
                return v >= std::numeric_limits<std::int32_t>::min() && v <= std::numeric_limits<std::int32_t>::max();
            case PlyType::uint32: return v >= 0 && v <= std::numeric_limits<std::uint32_t>::max();
            default: return true;
        }
    }

    const char* p_;
    const char* end_;
    std::uint64_t line_;
    std::string_view word_;
};

}  // namespace lsb::ply
