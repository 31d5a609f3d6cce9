#include "rays/pixel_file.h"

#include <fmt/format.h>

#include <cstddef>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <span>

#include "core/error.h"

namespace lsb {
namespace {

constexpr char kPixelMagic[8] = {'L', 'S', 'B', 'P', 'I', 'X', 'L', '\0'};

/// The message's ending for every refused pixel file: how to get a good one.
constexpr const char* kRecordAgain = "record the folder again with 'lsbench record'";

}  // namespace

std::string pixel_path(const std::string& dir, BatchKind kind) {
    return (std::filesystem::path(dir) / (batch_name(kind) + ".pixels")).string();
}

void write_pixels(const std::string& path, const RayBatch& batch) {
    const std::vector<RayPixel>& pixels = batch.pixels;
    if (pixels.size() != batch.rays.size())
        throw InputError(fmt::format("pixel file '{}': {} entries for a batch of {} rays", path, pixels.size(),
                                     batch.rays.size()));
    PixelHeader h{};
    std::memcpy(h.magic, kPixelMagic, sizeof kPixelMagic);
    h.version = kPixelVersion;
    h.kind = std::uint32_t(batch.kind);
    h.count = pixels.size();
    h.payload_crc = file_checksum(pixels.data(), pixels.size() * sizeof(RayPixel));
    h.header_crc = file_checksum(&h, offsetof(PixelHeader, header_crc));
    write_file_atomically(path, {std::as_bytes(std::span(&h, 1)), std::as_bytes(std::span(pixels))});
}

std::vector<RayPixel> read_pixels(const std::string& path, const RayBatch& batch) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(fmt::format("no pixel file '{}' for batch {}: {}", path, batch_name(batch.kind), kRecordAgain));
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    PixelHeader h{};
    if (bytes.size() < sizeof h) throw InputError(fmt::format("pixel file '{}' is truncated: {}", path, kRecordAgain));
    std::memcpy(static_cast<void*>(&h), bytes.data(), sizeof h);
    if (std::memcmp(h.magic, kPixelMagic, sizeof kPixelMagic) != 0)
        throw InputError(fmt::format("'{}' is not an lsbench pixel file (wrong magic)", path));
    if (h.header_crc != file_checksum(&h, offsetof(PixelHeader, header_crc)))
        throw InputError(fmt::format("pixel file '{}' has a corrupt header (checksum mismatch): {}", path, kRecordAgain));
    if (h.version != kPixelVersion)
        throw InputError(fmt::format("pixel file '{}' has format version {}; this lsbench reads version {}: {}", path,
                                     h.version, kPixelVersion, kRecordAgain));
    if (h.kind != std::uint32_t(batch.kind) || h.count != batch.rays.size())
        throw InputError(fmt::format("pixel file '{}' belongs to another batch (kind {}, {} entries; the batch is {}, "
                                     "{} rays): {}",
                                     path, h.kind, h.count, batch_name(batch.kind), batch.rays.size(), kRecordAgain));
    if (bytes.size() != sizeof h + h.count * sizeof(RayPixel))
        throw InputError(fmt::format("pixel file '{}' is truncated or padded: {} bytes, its header says {}: {}", path,
                                     bytes.size(), sizeof h + h.count * sizeof(RayPixel), kRecordAgain));
    std::vector<RayPixel> pixels(h.count);
    if (h.count > 0)  // an empty batch's vector has no storage to copy into
        std::memcpy(static_cast<void*>(pixels.data()), bytes.data() + sizeof h, h.count * sizeof(RayPixel));
    if (file_checksum(pixels.data(), pixels.size() * sizeof(RayPixel)) != h.payload_crc)
        throw InputError(fmt::format("pixel file '{}' is corrupt (payload checksum mismatch): {}", path, kRecordAgain));
    const std::uint64_t image = std::uint64_t(batch.resolution) * batch.resolution;
    for (std::size_t i = 0; i < pixels.size(); ++i)
        if (pixels[i].pixel >= image || pixels[i].segment > std::uint32_t(kMaxBounces) + 1)
            throw InputError(fmt::format("pixel file '{}': entry {} (pixel {}, segment {}) is outside a {}x{} image "
                                         "of at most {} segments: {}",
                                         path, i, pixels[i].pixel, pixels[i].segment, batch.resolution,
                                         batch.resolution, kMaxBounces + 1, kRecordAgain));
    return pixels;
}

}  // namespace lsb
