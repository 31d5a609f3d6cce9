#pragma once
/// Ray batch files (HARNESS.md, "Ray batches"): a versioned header, then the rays.
/// Reading never trusts the header: sizes and checksums are checked before any allocation.
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "core/ray.h"

namespace lsb {

/// primary = 0, mirror bounce K = K (1..10), shadow = 11, diffuse bounce K = 11 + K (12..21),
/// ao = 22, random = 23.
enum class BatchKind : std::uint32_t { primary = 0, shadow = 11, ao = 22, random = 23 };
inline constexpr int kMaxBounces = 10;
inline constexpr std::uint32_t kLastBatchKind = 23;

inline BatchKind bounce_kind(int k) { return BatchKind(std::uint32_t(k)); }
inline BatchKind diffuse_kind(int k) { return BatchKind(11u + std::uint32_t(k)); }
/// Mirror bounce K of the paper's workload (1..10), else 0.
int bounce_of(BatchKind kind);
/// Diffuse bounce K (1..10), else 0.
int diffuse_of(BatchKind kind);
/// Any-hit queries (shadow, ao): occluded or not; every other kind asks for the closest hit.
bool is_any_hit(BatchKind kind);
/// The paper's batches (primary, bounceK, shadow) rather than the incoherent ones.
bool is_paper_kind(BatchKind kind);
/// "primary", "bounce3", "shadow", "diffuse2", "ao", "random".
std::string batch_name(BatchKind kind);
/// Inverse of batch_name; nullopt for anything else.
std::optional<BatchKind> parse_batch_name(const std::string& name);
/// Every kind in workload order: primary, bounce1..10, shadow, diffuse1..10, ao, random.
std::vector<BatchKind> all_batch_kinds();

/// How a batch was recorded, beyond its scene, view and resolution (version 2 headers).
struct RecordParams {
    std::uint32_t bounces = 0;   ///< mirror or diffuse bounces of the recording
    std::uint32_t ao_rays = 0;   ///< ambient-occlusion rays per primary hit
    float ao_distance = 0;       ///< their tfar, as a fraction of the scene diagonal
    std::uint32_t seed = 0;      ///< of the counter-based generator
};

/// Where a ray of a recorded batch comes from.
struct RayPixel {
    std::uint32_t pixel = 0;    ///< y * resolution + x of the primary ray its path began with
    std::uint32_t segment = 0;  ///< 0 primary; bounceK and diffuseK: K; a shadow ray from the hit of
                                ///< segment L: L + 1; ao: 1; random: 0 (the pixel is its index)
};
static_assert(sizeof(RayPixel) == 8 && std::is_trivially_copyable_v<RayPixel>);

struct RayBatch {
    BatchKind kind = BatchKind::primary;
    std::uint64_t scene_hash = 0;
    std::uint32_t view = 0;
    std::uint32_t resolution = 0;
    RecordParams params;  ///< zeros for a version-1 file
    std::vector<Ray> rays;
    std::vector<RayPixel> pixels;  ///< one per ray as recorded (rays/pixel_file.h); empty when not known
};

/// On-disk header, little-endian, 64 bytes (version 2; version 1 had 48, without `params`).
struct BatchHeader {
    char magic[8];               ///< "LSBRAYS\0"
    std::uint32_t version;       ///< kBatchVersion
    std::uint32_t kind;          ///< BatchKind
    std::uint64_t count;         ///< rays that follow
    std::uint64_t scene_hash;    ///< Scene::hash of the scene recorded on
    std::uint32_t view;          ///< camera view index
    std::uint32_t resolution;    ///< image resolution of the primary rays
    RecordParams params;         ///< how it was recorded
    std::uint32_t payload_crc;   ///< CRC-32 of the ray bytes
    std::uint32_t header_crc;    ///< CRC-32 of the 60 bytes before it
};
static_assert(sizeof(BatchHeader) == 64);
static_assert(std::is_trivially_copyable_v<BatchHeader>);  // read and written with memcpy
inline constexpr std::uint32_t kBatchVersion = 2;
/// Bytes before the rays in a file of this version: 48 for version 1 (no RecordParams), 64 now.
constexpr std::size_t batch_header_bytes(std::uint32_t version) { return version == 1 ? 48 : sizeof(BatchHeader); }

/// How coherent a batch is, from its rays alone, in [0, 1]: the mean over consecutive groups of
/// 8 rays in batch order of (the mean cosine between each ray's direction and the group's mean
/// direction) x exp(-(mean distance of the group's origins to their centroid) / h), h one cell
/// of a 64^3 grid over the bounds of all origins (HARNESS.md, "Ray batches"). 1 for rays from
/// one point in one direction, near 0 for random rays; 0 for a batch without rays.
double batch_coherence(const std::vector<Ray>& rays);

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

/// CRC-32 (zlib's) of `bytes` bytes: the checksums of batch and hit files.
std::uint32_t file_checksum(const void* data, std::size_t bytes);
/// Writes the parts one after the other to a temporary name and renames it into place, so that
/// an interrupted write never leaves a file that looks complete. Throws InputError.
void write_file_atomically(const std::string& path, std::initializer_list<std::span<const std::byte>> parts);

/// Path of a batch in a ray folder: DIR/<name>.rays.
std::string batch_path(const std::string& dir, BatchKind kind);

}  // namespace lsb
