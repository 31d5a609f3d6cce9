#include "rays/batch_file.h"

#include <fmt/format.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>

#include "core/error.h"
#include "core/float_range.h"

namespace lsb {
namespace {

constexpr char kMagic[8] = {'L', 'S', 'B', 'R', 'A', 'Y', 'S', '\0'};

/// The 48-byte header of version 1 files, which still read (as params zeros).
struct BatchHeaderV1 {
    char magic[8];
    std::uint32_t version, kind;
    std::uint64_t count, scene_hash;
    std::uint32_t view, resolution, payload_crc, header_crc;
};
static_assert(sizeof(BatchHeaderV1) == batch_header_bytes(1));

struct FileCloser {
    void operator()(std::FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

}  // namespace

std::uint32_t file_checksum(const void* data, std::size_t bytes) {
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

void write_file_atomically(const std::string& path, std::initializer_list<std::span<const std::byte>> parts) {
    const std::string tmp = fmt::format("{}.tmp.{}", path, ::getpid());
    {
        File f(std::fopen(tmp.c_str(), "wb"));
        if (!f) throw InputError(fmt::format("cannot write '{}': {}", path, std::strerror(errno)));
        bool ok = true;
        for (const auto& part : parts) ok = ok && (part.empty() || std::fwrite(part.data(), part.size(), 1, f.get()) == 1);
        if (!ok || std::fflush(f.get()) != 0) {
            std::remove(tmp.c_str());
            throw InputError(fmt::format("cannot write '{}': {}", path, std::strerror(errno)));
        }
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
        std::remove(tmp.c_str());
        throw InputError(fmt::format("cannot write '{}': {}", path, std::strerror(errno)));
    }
}

int bounce_of(BatchKind kind) {
    const auto k = std::uint32_t(kind);
    return k >= 1 && k <= std::uint32_t(kMaxBounces) ? int(k) : 0;
}

int diffuse_of(BatchKind kind) {
    const auto k = std::uint32_t(kind);
    return k >= 12 && k <= 21 ? int(k - 11) : 0;
}

bool is_any_hit(BatchKind kind) { return kind == BatchKind::shadow || kind == BatchKind::ao; }

bool is_paper_kind(BatchKind kind) { return std::uint32_t(kind) <= std::uint32_t(BatchKind::shadow); }

std::string batch_name(BatchKind kind) {
    if (kind == BatchKind::primary) return "primary";
    if (kind == BatchKind::shadow) return "shadow";
    if (kind == BatchKind::ao) return "ao";
    if (kind == BatchKind::random) return "random";
    if (diffuse_of(kind)) return fmt::format("diffuse{}", diffuse_of(kind));
    return fmt::format("bounce{}", std::uint32_t(kind));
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
    for (int k = 1; k <= kMaxBounces; ++k) kinds.push_back(diffuse_kind(k));
    kinds.push_back(BatchKind::ao);
    kinds.push_back(BatchKind::random);
    return kinds;
}

double batch_coherence(const std::vector<Ray>& rays) {
    if (rays.empty()) return 0.0;
    Aabb bounds;
    for (const Ray& r : rays) bounds.extend(r.org);
    // The length scale of "near": one cell of a 64^3 grid over the origins' bounds.
    const double scale = std::max(double(bounds.diagonal()) / 64.0, 1e-30);
    constexpr std::size_t kGroup = 8;
    double sum = 0.0;
    std::size_t groups = 0;
    for (std::size_t g = 0; g < rays.size(); g += kGroup) {
        const std::size_t end = std::min(rays.size(), g + kGroup), size = end - g;
        Vec3 mean_dir(0.0f);
        double centroid[3] = {0, 0, 0};  // in double: equal origins give a spread of exactly 0
        for (std::size_t i = g; i < end; ++i) {
            mean_dir = mean_dir + normalize(rays[i].dir);
            for (int a = 0; a < 3; ++a) centroid[a] += double(rays[i].org[a]) / double(size);
        }
        const float len = length(mean_dir);
        double cosine = 0.0, spread = 0.0;
        for (std::size_t i = g; i < end; ++i) {
            if (len > 0.0f) cosine += std::max(0.0f, dot(normalize(rays[i].dir), mean_dir / len));
            double d2 = 0.0;
            for (int a = 0; a < 3; ++a) d2 += (rays[i].org[a] - centroid[a]) * (rays[i].org[a] - centroid[a]);
            spread += std::sqrt(d2);
        }
        sum += cosine / double(size) * std::exp(-spread / double(size) / scale);
        ++groups;
    }
    return sum / double(groups);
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
    h.params = batch.params;
    h.payload_crc = file_checksum(batch.rays.data(), batch.rays.size() * sizeof(Ray));
    h.header_crc = file_checksum(&h, offsetof(BatchHeader, header_crc));
    write_file_atomically(path, {std::as_bytes(std::span(&h, 1)), std::as_bytes(std::span(batch.rays))});
}

namespace {

/// Opens the file and validates its header against its size; leaves the stream at the rays.
BatchHeader open_and_check(const std::string& path, std::optional<std::uint64_t> expected_scene_hash, File& f) {
    f.reset(std::fopen(path.c_str(), "rb"));
    if (!f) throw InputError(fmt::format("cannot read ray batch '{}': {}", path, std::strerror(errno)));
    std::error_code ec;
    const auto size = std::filesystem::file_size(path, ec);
    if (ec) throw InputError(fmt::format("cannot read ray batch '{}': {}", path, ec.message()));

    // Magic and version first: they say how long the header is.
    char start[12];
    if (size < sizeof(BatchHeaderV1) || std::fread(start, sizeof start, 1, f.get()) != 1)
        throw InputError(fmt::format("ray batch '{}' is truncated: {} bytes, the header alone is at least {}", path, size,
                                     sizeof(BatchHeaderV1)));
    if (std::memcmp(start, kMagic, sizeof kMagic) != 0)
        throw InputError(fmt::format("'{}' is not an lsbench ray batch (wrong magic)", path));
    std::uint32_t version;
    std::memcpy(&version, start + 8, sizeof version);
    BatchHeader h{};
    std::size_t header_bytes = sizeof h;
    if (version == 1) {
        BatchHeaderV1 v1{};
        std::memcpy(&v1, start, sizeof start);
        if (std::fread(reinterpret_cast<char*>(&v1) + sizeof start, sizeof v1 - sizeof start, 1, f.get()) != 1)
            throw InputError(fmt::format("ray batch '{}' is truncated", path));
        if (v1.header_crc != file_checksum(&v1, offsetof(BatchHeaderV1, header_crc)))
            throw InputError(fmt::format("ray batch '{}' has a corrupt header (checksum mismatch)", path));
        std::memcpy(h.magic, v1.magic, sizeof h.magic);
        h.version = 1, h.kind = v1.kind, h.count = v1.count, h.scene_hash = v1.scene_hash;
        h.view = v1.view, h.resolution = v1.resolution, h.payload_crc = v1.payload_crc;
        header_bytes = sizeof v1;
    } else if (version == kBatchVersion) {
        std::memcpy(static_cast<void*>(&h), start, sizeof start);  // a trivially copyable header
        if (size < sizeof h || std::fread(reinterpret_cast<char*>(&h) + sizeof start, sizeof h - sizeof start, 1, f.get()) != 1)
            throw InputError(fmt::format("ray batch '{}' is truncated: {} bytes, the header alone is {}", path, size, sizeof h));
        if (h.header_crc != file_checksum(&h, offsetof(BatchHeader, header_crc)))
            throw InputError(fmt::format("ray batch '{}' has a corrupt header (checksum mismatch)", path));
    } else {
        throw InputError(fmt::format("ray batch '{}' has format version {}; this lsbench reads versions 1 and {} "
                                     "(record it again with 'lsbench record')",
                                     path, version, kBatchVersion));
    }
    if (h.kind > kLastBatchKind || (version == 1 && h.kind > std::uint32_t(BatchKind::shadow)))
        throw InputError(fmt::format("ray batch '{}' has an unknown batch kind {}", path, h.kind));
    if (h.count > (size - header_bytes) / sizeof(Ray) || size != header_bytes + h.count * sizeof(Ray))
        throw InputError(fmt::format("ray batch '{}' is truncated or padded: header says {} rays ({} bytes), file has {} bytes",
                                     path, h.count, header_bytes + h.count * sizeof(Ray), size));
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
    batch.params = h.params;
    batch.rays.resize(h.count);
    if (h.count > 0 && std::fread(batch.rays.data(), sizeof(Ray), h.count, f.get()) != h.count)
        throw InputError(fmt::format("ray batch '{}' is truncated", path));
    if (file_checksum(batch.rays.data(), batch.rays.size() * sizeof(Ray)) != h.payload_crc)
        throw InputError(fmt::format("ray batch '{}' is corrupt (payload checksum mismatch)", path));
    check_rays_in_range(batch.rays, fmt::format("ray batch '{}'", path));
    return batch;
}

}  // namespace lsb
