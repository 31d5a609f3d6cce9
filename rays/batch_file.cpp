#include "rays/batch_file.h"

#include <fmt/format.h>
#include <unistd.h>
#include <zlib.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>

#include "core/error.h"
#include "core/float_range.h"

namespace lsb {
namespace {

constexpr char kMagic[8] = {'L', 'S', 'B', 'R', 'A', 'Y', 'S', '\0'};

std::uint32_t crc_of(const void* data, std::size_t bytes) {
    uLong crc = crc32(0L, Z_NULL, 0);
    const auto* p = static_cast<const Bytef*>(data);
    while (bytes > 0) {  // zlib takes uInt lengths
        const uInt n = uInt(std::min<std::size_t>(bytes, 1u << 30));
        crc = crc32(crc, p, n);
        p += n;
        bytes -= n;
    }
    return std::uint32_t(crc);
}

struct FileCloser {
    void operator()(std::FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

}  // namespace

bool is_shadow(BatchKind kind) { return kind == BatchKind::shadow; }

std::string batch_name(BatchKind kind) {
    const auto k = std::uint32_t(kind);
    if (kind == BatchKind::primary) return "primary";
    if (kind == BatchKind::shadow) return "shadow";
    return fmt::format("bounce{}", k);
}

std::optional<BatchKind> parse_batch_name(const std::string& name) {
    for (BatchKind k : all_batch_kinds())
        if (batch_name(k) == name) return k;
    return std::nullopt;
}

std::vector<BatchKind> all_batch_kinds() {
    std::vector<BatchKind> kinds{BatchKind::primary};
    for (int k = 1; k <= kMaxBounces; ++k) kinds.push_back(bounce_kind(k));
    kinds.push_back(BatchKind::shadow);
    return kinds;
}

std::string batch_path(const std::string& dir, BatchKind kind) {
    return (std::filesystem::path(dir) / (batch_name(kind) + ".rays")).string();
}

void write_batch(const std::string& path, const RayBatch& batch) {
    BatchHeader h{};
    std::memcpy(h.magic, kMagic, sizeof kMagic);
    h.version = kBatchVersion;
    h.kind = std::uint32_t(batch.kind);
    h.count = batch.rays.size();
    h.scene_hash = batch.scene_hash;
    h.view = batch.view;
    h.resolution = batch.resolution;
    h.payload_crc = crc_of(batch.rays.data(), batch.rays.size() * sizeof(Ray));
    h.header_crc = crc_of(&h, offsetof(BatchHeader, header_crc));

    const std::string tmp = fmt::format("{}.tmp.{}", path, ::getpid());
    {
        File f(std::fopen(tmp.c_str(), "wb"));
        if (!f) throw InputError(fmt::format("cannot write '{}': {}", path, std::strerror(errno)));
        const bool ok = std::fwrite(&h, sizeof h, 1, f.get()) == 1 &&
                        (batch.rays.empty() ||
                         std::fwrite(batch.rays.data(), sizeof(Ray), batch.rays.size(), f.get()) == batch.rays.size()) &&
                        std::fflush(f.get()) == 0;
        if (!ok) {
            std::remove(tmp.c_str());
            throw InputError(fmt::format("cannot write '{}': {}", path, std::strerror(errno)));
        }
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
        std::remove(tmp.c_str());
        throw InputError(fmt::format("cannot write '{}': {}", path, std::strerror(errno)));
    }
}

namespace {

/// Opens the file and validates its header against its size; leaves the stream at the rays.
BatchHeader open_and_check(const std::string& path, std::optional<std::uint64_t> expected_scene_hash, File& f) {
    f.reset(std::fopen(path.c_str(), "rb"));
    if (!f) throw InputError(fmt::format("cannot read ray batch '{}': {}", path, std::strerror(errno)));
    std::error_code ec;
    const auto size = std::filesystem::file_size(path, ec);
    if (ec) throw InputError(fmt::format("cannot read ray batch '{}': {}", path, ec.message()));

    BatchHeader h{};
    if (size < sizeof h || std::fread(&h, sizeof h, 1, f.get()) != 1)
        throw InputError(fmt::format("ray batch '{}' is truncated: {} bytes, the header alone is {}", path, size, sizeof h));
    if (std::memcmp(h.magic, kMagic, sizeof kMagic) != 0)
        throw InputError(fmt::format("'{}' is not an lsbench ray batch (wrong magic)", path));
    if (h.header_crc != crc_of(&h, offsetof(BatchHeader, header_crc)))
        throw InputError(fmt::format("ray batch '{}' has a corrupt header (checksum mismatch)", path));
    if (h.version != kBatchVersion)
        throw InputError(fmt::format("ray batch '{}' has format version {}; this lsbench reads version {}", path,
                                     h.version, kBatchVersion));
    if (h.kind > std::uint32_t(BatchKind::shadow))
        throw InputError(fmt::format("ray batch '{}' has an unknown batch kind {}", path, h.kind));
    if (h.count > (size - sizeof h) / sizeof(Ray) || size != sizeof h + h.count * sizeof(Ray))
        throw InputError(fmt::format("ray batch '{}' is truncated or padded: header says {} rays ({} bytes), file has {} bytes",
                                     path, h.count, sizeof h + h.count * sizeof(Ray), size));
    if (expected_scene_hash && *expected_scene_hash != h.scene_hash)
        throw InputError(fmt::format("ray batch '{}' was recorded on another scene (scene hash {:016x}, expected {:016x})",
                                     path, h.scene_hash, *expected_scene_hash));
    return h;
}

}  // namespace

void check_rays_in_range(std::span<const Ray> rays, const std::string& source) {
    for (std::size_t i = 0; i < rays.size(); ++i) {
        const Ray& r = rays[i];
        if (!is_traceable(r) || ray_in_range(r)) continue;
        throw InputError(fmt::format("{}: ray {} (origin ({:g}, {:g}, {:g}), direction ({:g}, {:g}, {:g})) is outside the "
                                     "supported range: {}",
                                     source, i, r.org.x, r.org.y, r.org.z, r.dir.x, r.dir.y, r.dir.z, ray_range_text()));
    }
}

BatchHeader read_batch_header(const std::string& path, std::optional<std::uint64_t> expected_scene_hash) {
    File f;
    return open_and_check(path, expected_scene_hash, f);
}

RayBatch read_batch(const std::string& path, std::optional<std::uint64_t> expected_scene_hash) {
    File f;
    const BatchHeader h = open_and_check(path, expected_scene_hash, f);
    RayBatch batch;
    batch.kind = BatchKind(h.kind);
    batch.scene_hash = h.scene_hash;
    batch.view = h.view;
    batch.resolution = h.resolution;
    batch.rays.resize(h.count);
    if (h.count > 0 && std::fread(batch.rays.data(), sizeof(Ray), h.count, f.get()) != h.count)
        throw InputError(fmt::format("ray batch '{}' is truncated", path));
    if (crc_of(batch.rays.data(), batch.rays.size() * sizeof(Ray)) != h.payload_crc)
        throw InputError(fmt::format("ray batch '{}' is corrupt (payload checksum mismatch)", path));
    check_rays_in_range(batch.rays, fmt::format("ray batch '{}'", path));
    return batch;
}

}  // namespace lsb
