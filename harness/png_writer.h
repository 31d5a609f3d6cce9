#pragma once
/// A minimal PNG encoder (8-bit RGB, no interlace, filter 0): signature, IHDR, one IDAT
/// compressed with zlib, IEND. Enough for renders and heat maps.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace lsb {

/// The PNG file bytes of a width x height image, `rgb` row-major from the top, 3 bytes a pixel.
std::vector<std::uint8_t> encode_png(int width, int height, std::span<const std::uint8_t> rgb);
/// Encodes and writes; throws InputError when the file cannot be written.
void write_png(const std::string& path, int width, int height, std::span<const std::uint8_t> rgb);

}  // namespace lsb
