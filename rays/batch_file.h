#pragma once
/// Ray batch files (HARNESS.md, "Ray batches"): a versioned header, then the rays.
/// Reading never trusts the header: sizes and checksums are checked before any allocation.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/ray.h"

namespace lsb {

/// primary = 0, bounce K = K (1..10), shadow = 11.
enum class BatchKind : std::uint32_t { primary = 0, shadow = 11 };
inline constexpr int kMaxBounces = 10;

inline BatchKind bounce_kind(int k) { return BatchKind(std::uint32_t(k)); }
bool is_shadow(BatchKind kind);
/// "primary", "bounce3", "shadow".
std::string batch_name(BatchKind kind);
/// Inverse of batch_name; nullopt for anything else.
std::optional<BatchKind> parse_batch_name(const std::string& name);
/// Every kind in workload order: primary, bounce1..10, shadow.
std::vector<BatchKind> all_batch_kinds();

struct RayBatch {
    BatchKind kind = BatchKind::primary;
    std::uint64_t scene_hash = 0;
    std::uint32_t view = 0;
    std::uint32_t resolution = 0;
    std::vector<Ray> rays;
};

/// On-disk header, little-endian, 48 bytes.
struct BatchHeader {
    char magic[8];               ///< "LSBRAYS\0"
    std::uint32_t version;       ///< kBatchVersion
    std::uint32_t kind;          ///< BatchKind
    std::uint64_t count;         ///< rays that follow
    std::uint64_t scene_hash;    ///< Scene::hash of the scene recorded on
    std::uint32_t view;          ///< camera view index
    std::uint32_t resolution;    ///< image resolution of the primary rays
    std::uint32_t payload_crc;   ///< CRC-32 of the ray bytes
    std::uint32_t header_crc;    ///< CRC-32 of the 44 bytes before it
};
static_assert(sizeof(BatchHeader) == 48);
inline constexpr std::uint32_t kBatchVersion = 1;

/// Writes to a temporary name and renames it into place: an interrupted write never leaves
/// a file that looks complete. Throws InputError when the folder cannot be written.
void write_batch(const std::string& path, const RayBatch& batch);
/// Throws InputError on a missing, truncated or corrupt file, (when expected_scene_hash is
/// given) a file recorded on another scene, or a traceable ray outside the supported range.
RayBatch read_batch(const std::string& path, std::optional<std::uint64_t> expected_scene_hash = std::nullopt);
/// The checks of read_batch that need only the header and the file size (not the payload
/// checksum): cheap enough to run on every batch before any long work starts.
BatchHeader read_batch_header(const std::string& path, std::optional<std::uint64_t> expected_scene_hash = std::nullopt);

/// Throws InputError, naming `source`, the ray and the limits, when a traceable ray (core/ray.h)
/// is outside the supported range (core/float_range.h). Untraceable rays stay misses.
void check_rays_in_range(std::span<const Ray> rays, const std::string& source);

/// Path of a batch in a ray folder: DIR/<name>.rays.
std::string batch_path(const std::string& dir, BatchKind kind);

}  // namespace lsb
