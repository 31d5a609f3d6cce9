#pragma once
/// Pixel files (HARNESS.md, "Pixel files"): beside each batch <name>.rays, <name>.pixels says for
/// every ray the pixel its path began at and which segment of the path it is, so that the
/// rays that follow a pixel can be traced in the same tiled order as the pixel's primary ray
/// (`--order tile8`). Batch files stay as they were; a folder without pixel files still
/// traces in every other order.
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

#include "rays/batch_file.h"

namespace lsb {

/// On-disk header, little-endian, 32 bytes.
struct PixelHeader {
    char magic[8];               ///< "LSBPIXL\0"
    std::uint32_t version;       ///< kPixelVersion
    std::uint32_t kind;          ///< the BatchKind of the batch it belongs to
    std::uint64_t count;         ///< entries that follow, one per ray of the batch
    std::uint32_t payload_crc;   ///< CRC-32 of the entries
    std::uint32_t header_crc;    ///< CRC-32 of the 28 bytes before it
};
static_assert(sizeof(PixelHeader) == 32 && std::is_trivially_copyable_v<PixelHeader>);
inline constexpr std::uint32_t kPixelVersion = 1;

/// DIR/<name>.pixels.
std::string pixel_path(const std::string& dir, BatchKind kind);
/// Writes batch.pixels (one per ray) atomically. Throws InputError.
void write_pixels(const std::string& path, const RayBatch& batch);
/// The pixel file of `batch`, checked against it: its kind, one entry per ray, its checksums, every
/// pixel inside the batch's resolution and every segment at most kMaxBounces + 1. Throws
/// InputError naming the file, and how to make it again, on anything else.
std::vector<RayPixel> read_pixels(const std::string& path, const RayBatch& batch);

}  // namespace lsb
