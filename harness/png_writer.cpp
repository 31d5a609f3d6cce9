#include "harness/png_writer.h"

#include <fmt/format.h>
#include <zlib.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "core/error.h"

namespace lsb {
namespace {

void put_u32(std::vector<std::uint8_t>& out, std::uint32_t v) {  // big-endian, as PNG wants
    for (int shift = 24; shift >= 0; shift -= 8) out.push_back(std::uint8_t(v >> shift));
}

/// Length, type, data, and the CRC-32 of type and data.
void put_chunk(std::vector<std::uint8_t>& out, const char type[4], const std::vector<std::uint8_t>& data) {
    put_u32(out, std::uint32_t(data.size()));
    const std::size_t type_at = out.size();
    out.insert(out.end(), type, type + 4);
    out.insert(out.end(), data.begin(), data.end());
    const uLong crc = crc32(crc32(0L, Z_NULL, 0), out.data() + type_at, uInt(out.size() - type_at));
    put_u32(out, std::uint32_t(crc));
}

}  // namespace

std::vector<std::uint8_t> encode_png(int width, int height, std::span<const std::uint8_t> rgb) {
    if (width < 1 || height < 1 || rgb.size() != std::size_t(width) * std::size_t(height) * 3)
        throw std::invalid_argument("encode_png: the pixels do not match the size");
    std::vector<std::uint8_t> out = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};

    std::vector<std::uint8_t> ihdr;
    put_u32(ihdr, std::uint32_t(width));
    put_u32(ihdr, std::uint32_t(height));
    ihdr.insert(ihdr.end(), {8, 2, 0, 0, 0});  // 8 bits, RGB, deflate, filter method 0, no interlace
    put_chunk(out, "IHDR", ihdr);

    const std::size_t row_bytes = std::size_t(width) * 3;
    std::vector<std::uint8_t> raw;  // every scanline starts with its filter type, 0 (none)
    raw.reserve((row_bytes + 1) * std::size_t(height));
    for (int y = 0; y < height; ++y) {
        raw.push_back(0);
        const auto row = rgb.subspan(std::size_t(y) * row_bytes, row_bytes);
        raw.insert(raw.end(), row.begin(), row.end());
    }
    uLongf packed_size = compressBound(uLong(raw.size()));
    std::vector<std::uint8_t> idat(packed_size);
    if (compress2(idat.data(), &packed_size, raw.data(), uLong(raw.size()), Z_BEST_SPEED) != Z_OK)
        throw std::runtime_error("encode_png: zlib compress failed");
    idat.resize(packed_size);
    put_chunk(out, "IDAT", idat);
    put_chunk(out, "IEND", {});
    return out;
}

void write_png(const std::string& path, int width, int height, std::span<const std::uint8_t> rgb) {
    const std::vector<std::uint8_t> bytes = encode_png(width, height, rgb);
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) throw InputError(fmt::format("cannot write '{}': {}", path, std::strerror(errno)));
    const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
    if (std::fclose(f) != 0 || !ok) throw InputError(fmt::format("cannot write '{}': {}", path, std::strerror(errno)));
}

}  // namespace lsb
