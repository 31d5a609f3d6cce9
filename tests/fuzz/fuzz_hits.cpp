// libFuzzer target: the hit file reader (rays/hit_file.h), against one fixed batch. The custom
// mutator repairs the header and payload CRC-32s of most mutants, and of half of them sets the
// batch's ray checksum, so that the checks behind them (kind, count against the batch and the
// size, scene hash) are reached. An accepted file must hold one answer per ray, be exactly as
// long as they say, read back the same once rewritten, and be refused for another scene.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "core/error.h"
#include "rays/hit_file.h"
#include "tests/fuzz/fuzz_check.h"
#include "tests/fuzz/temp_input.h"

extern "C" std::size_t LLVMFuzzerMutate(std::uint8_t* data, std::size_t size, std::size_t max_size);

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

/// The batch every input answers: the first three rays of make_corpus.py's RAYS.
const lsb::RayBatch& the_batch() {
    static const lsb::RayBatch batch = [] {
        lsb::RayBatch b;
        b.kind = lsb::BatchKind::primary;
        b.scene_hash = 0x1234ABCD5678EF90ull;
        b.rays = {{{0, 0, 5}, 0, {0, 0, -1}, kInf}, {{0.25f, 0.5f, 5}, 0.001f, {0.1f, 0, -1}, 10},
                  {{-1, -1, -1}, 0, {1, 1, 1}, kInf}};
        return b;
    }();
    return batch;
}

bool same_records(const std::vector<lsb::HitRecord>& a, const std::vector<lsb::HitRecord>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(lsb::HitRecord)) == 0;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    lsb::fuzz::TempInput::make("fuzz_hits");
    return 0;
}

extern "C" std::size_t LLVMFuzzerCustomMutator(std::uint8_t* data, std::size_t size, std::size_t max_size,
                                               unsigned int seed) {
    size = LLVMFuzzerMutate(data, size, max_size);
    constexpr std::size_t kHeader = sizeof(lsb::HitFileHeader);
    if (size < kHeader || seed % 8 == 0) return size;  // an eighth keep whatever checksums they have
    if (seed % 2 == 1) {
        const auto& rays_of = the_batch().rays;  // the header's rays_crc: CRC-32 of the ray bytes
        const std::uint32_t rays = lsb::file_checksum(rays_of.data(), rays_of.size() * sizeof(lsb::Ray));
        std::memcpy(data + offsetof(lsb::HitFileHeader, rays_crc), &rays, 4);
    }
    const std::uint32_t payload = lsb::file_checksum(data + kHeader, size - kHeader);
    std::memcpy(data + offsetof(lsb::HitFileHeader, payload_crc), &payload, 4);
    const std::uint32_t header = lsb::file_checksum(data, offsetof(lsb::HitFileHeader, header_crc));
    std::memcpy(data + offsetof(lsb::HitFileHeader, header_crc), &header, 4);
    return size;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const lsb::fuzz::TempInput& input = lsb::fuzz::TempInput::make("fuzz_hits");
    input.write(data, size);
    const lsb::RayBatch& batch = the_batch();
    std::vector<lsb::HitRecord> hits;
    try {
        hits = lsb::read_hits(input.path(), batch);
    } catch (const lsb::InputError&) {
        return 0;
    }
    if (hits.size() != batch.rays.size()) lsb::fuzz::fail("fuzz_hits", "accepted another count of answers");
    if (size != sizeof(lsb::HitFileHeader) + hits.size() * sizeof(lsb::HitRecord))
        lsb::fuzz::fail("fuzz_hits", "accepted a file longer or shorter than its answers");
    try {
        const std::string again = input.path() + ".again";
        lsb::write_hits(again, batch, hits);
        const bool same = same_records(lsb::read_hits(again, batch), hits);
        std::remove(again.c_str());
        if (!same) lsb::fuzz::fail("fuzz_hits", "answers read back differ from the ones written");
    } catch (const lsb::InputError&) {
        lsb::fuzz::fail("fuzz_hits", "refused to write or read back answers it had accepted");
    }
    lsb::RayBatch other = batch;
    other.scene_hash ^= 1;
    try {
        lsb::read_hits(input.path(), other);
        lsb::fuzz::fail("fuzz_hits", "accepted answers for another scene's batch");
    } catch (const lsb::InputError&) {
    }
    return 0;
}
