#pragma once
/// Hit files (HARNESS.md, "Hit files"): one tracer's answers to one ray batch, so that a tracer
/// outside lsbench (another language, a GPU) can be checked ray by ray against Embree. A
/// 48-byte header binds the file to its batch (kind, ray count, scene hash and the CRC-32 of
/// the batch's rays), then one 8-byte record per ray, in batch order.
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "rays/batch_file.h"

namespace lsb {

/// One ray's answer. Closest-hit batches: the primitive hit and its t, or prim = kHitMiss.
/// Any-hit batches (shadow, ao): prim = kHitMiss when nothing blocks the segment, else a
/// primitive that blocks it and its t (which decides a tie when Embree disagrees).
struct HitRecord {
    float t = std::numeric_limits<float>::infinity();  ///< what a miss writes
    std::uint32_t prim = kNoHit;
};
static_assert(sizeof(HitRecord) == 8);
inline constexpr std::uint32_t kHitMiss = kNoHit;

/// On-disk header, little-endian, 48 bytes.
struct HitFileHeader {
    char magic[8];              ///< "LSBHITS\0"
    std::uint32_t version;      ///< kHitFileVersion
    std::uint32_t kind;         ///< BatchKind of the batch answered
    std::uint64_t count;        ///< records that follow: the batch's rays
    std::uint64_t scene_hash;   ///< the batch's Scene::hash
    std::uint32_t rays_crc;     ///< the batch's payload checksum (CRC-32 of its ray bytes)
    std::uint32_t payload_crc;  ///< CRC-32 of the records
    std::uint32_t reserved;     ///< 0
    std::uint32_t header_crc;   ///< CRC-32 of the 44 bytes before it
};
static_assert(sizeof(HitFileHeader) == 48);
inline constexpr std::uint32_t kHitFileVersion = 1;

/// Writes the answers to `batch` (one record per ray, in batch order) through a temporary name.
/// Throws InputError when the count differs from the batch's or the folder cannot be written.
void write_hits(const std::string& path, const RayBatch& batch, const std::vector<HitRecord>& hits);
/// Reads the answers to `batch`; throws InputError, naming the file and what is wrong, on a
/// missing, truncated, padded or corrupt file or one that answers another batch.
std::vector<HitRecord> read_hits(const std::string& path, const RayBatch& batch);

/// Path of a batch's answers in a hit folder: DIR/<name>.hits.
std::string hits_path(const std::string& dir, BatchKind kind);

}  // namespace lsb
