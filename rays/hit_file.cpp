#include "rays/hit_file.h"

#include <fmt/format.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>

#include "core/error.h"

namespace lsb {
namespace {

constexpr char kHitMagic[8] = {'L', 'S', 'B', 'H', 'I', 'T', 'S', '\0'};

std::uint32_t rays_checksum(const RayBatch& batch) {
    return file_checksum(batch.rays.data(), batch.rays.size() * sizeof(Ray));
}

struct FileCloser {
    void operator()(std::FILE* f) const { std::fclose(f); }
};

/// What in the header does not answer `batch`, or empty.
std::string binding_error(const HitFileHeader& h, const RayBatch& batch) {
    if (h.kind != std::uint32_t(batch.kind))
        return fmt::format("answers batch {}, not {}",
                           h.kind <= kLastBatchKind ? batch_name(BatchKind(h.kind)) : fmt::format("kind {}", h.kind),
                           batch_name(batch.kind));
    if (h.count != batch.rays.size()) return fmt::format("holds {} answers for {} rays", h.count, batch.rays.size());
    if (h.scene_hash != batch.scene_hash)
        return fmt::format("was traced on another scene (scene hash {:016x}, the batch's {:016x})", h.scene_hash,
                           batch.scene_hash);
    if (const std::uint32_t crc = rays_checksum(batch); h.rays_crc != crc)
        return fmt::format("answers other rays (ray checksum {:08x}, the batch's {:08x})", h.rays_crc, crc);
    return {};
}

}  // namespace

std::string hits_path(const std::string& dir, BatchKind kind) {
    return (std::filesystem::path(dir) / (batch_name(kind) + ".hits")).string();
}

void write_hits(const std::string& path, const RayBatch& batch, const std::vector<HitRecord>& hits) {
    if (hits.size() != batch.rays.size())
        throw InputError(fmt::format("hit file '{}': {} answers for {} rays", path, hits.size(), batch.rays.size()));
    HitFileHeader h{};
    std::memcpy(h.magic, kHitMagic, sizeof kHitMagic);
    h.version = kHitFileVersion;
    h.kind = std::uint32_t(batch.kind);
    h.count = hits.size();
    h.scene_hash = batch.scene_hash;
    h.rays_crc = rays_checksum(batch);
    h.payload_crc = file_checksum(hits.data(), hits.size() * sizeof(HitRecord));
    h.header_crc = file_checksum(&h, offsetof(HitFileHeader, header_crc));
    write_file_atomically(path, {std::as_bytes(std::span(&h, 1)), std::as_bytes(std::span(hits))});
}

std::vector<HitRecord> read_hits(const std::string& path, const RayBatch& batch) {
    std::error_code ec;
    const auto size = std::filesystem::file_size(path, ec);
    if (ec) throw InputError(fmt::format("hit file '{}' cannot be read: {}", path, ec.message()));
    std::unique_ptr<std::FILE, FileCloser> f(std::fopen(path.c_str(), "rb"));
    if (!f) throw InputError(fmt::format("hit file '{}' cannot be opened: {}", path, std::strerror(errno)));
    HitFileHeader h{};
    if (size < sizeof h || std::fread(&h, sizeof h, 1, f.get()) != 1)
        throw InputError(fmt::format("hit file '{}' is truncated: {} bytes, the header alone is {}", path, size, sizeof h));
    if (std::memcmp(h.magic, kHitMagic, sizeof kHitMagic) != 0)
        throw InputError(fmt::format("'{}' is not an lsbench hit file (bad magic)", path));
    if (h.version != kHitFileVersion)
        throw InputError(fmt::format("hit file '{}' has format version {}; this lsbench reads version {}", path, h.version,
                                     kHitFileVersion));
    if (h.header_crc != file_checksum(&h, offsetof(HitFileHeader, header_crc)))
        throw InputError(fmt::format("hit file '{}' has a corrupt header (checksum mismatch)", path));
    if (const std::string why = binding_error(h, batch); !why.empty())
        throw InputError(fmt::format("hit file '{}' {}: it does not answer this batch", path, why));
    if (size != sizeof h + h.count * sizeof(HitRecord))
        throw InputError(fmt::format("hit file '{}' is truncated or padded: {} answers take {} bytes, the file has {}",
                                     path, h.count, sizeof h + h.count * sizeof(HitRecord), size));
    std::vector<HitRecord> hits(h.count);
    if (h.count > 0 && std::fread(hits.data(), sizeof(HitRecord), h.count, f.get()) != h.count)
        throw InputError(fmt::format("hit file '{}' is truncated", path));
    if (file_checksum(hits.data(), hits.size() * sizeof(HitRecord)) != h.payload_crc)
        throw InputError(fmt::format("hit file '{}' is corrupt (payload checksum mismatch)", path));
    return hits;
}

}  // namespace lsb
