// libFuzzer target: the ray batch reader. read_batch takes a path, so every input is written
// to one temporary file (in /dev/shm when there is one). The custom mutator repairs the two
// CRC-32s of most mutants: without it nearly every input would stop at the header checksum
// and the checks behind it (version, kind, count against the size, payload) would go unfuzzed.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include "core/error.h"
#include "rays/batch_file.h"
#include "tests/fuzz/fuzz_check.h"
#include "tests/fuzz/temp_input.h"

extern "C" std::size_t LLVMFuzzerMutate(std::uint8_t* data, std::size_t size, std::size_t max_size);

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    lsb::fuzz::TempInput::make("fuzz_batch");
    return 0;
}

extern "C" std::size_t LLVMFuzzerCustomMutator(std::uint8_t* data, std::size_t size, std::size_t max_size,
                                               unsigned int seed) {
    size = LLVMFuzzerMutate(data, size, max_size);
    if (size < 12 || seed % 8 == 0) return size;  // an eighth keep whatever checksums they have
    // The version says how long the header is; the two checksums are its last 8 bytes.
    std::uint32_t version;
    std::memcpy(&version, data + 8, 4);
    const std::size_t header_bytes = lsb::batch_header_bytes(version);
    if (size < header_bytes) return size;
    if (seed % 8 != 1) {
        const std::uint32_t payload = lsb::file_checksum(data + header_bytes, size - header_bytes);
        std::memcpy(data + header_bytes - 8, &payload, 4);
    }
    const std::uint32_t header = lsb::file_checksum(data, header_bytes - 4);
    std::memcpy(data + header_bytes - 4, &header, 4);
    return size;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const lsb::fuzz::TempInput& input = lsb::fuzz::TempInput::make("fuzz_batch");
    input.write(data, size);
    const std::string& temp_path = input.path();
    std::uint64_t header_count = 0;
    std::size_t header_bytes = 0;
    try {
        const lsb::BatchHeader header = lsb::read_batch_header(temp_path);
        header_count = header.count;
        header_bytes = lsb::batch_header_bytes(header.version);
    } catch (const lsb::InputError&) {
        return 0;
    }
    try {
        const lsb::RayBatch batch = lsb::read_batch(temp_path);
        if (batch.rays.size() != header_count || header_bytes + header_count * sizeof(lsb::Ray) != size)
            lsb::fuzz::fail("fuzz_batch", "read_batch returned another ray count than the header and size say");
        // The same file checked against another scene must be refused, never read.
        lsb::read_batch(temp_path, batch.scene_hash ^ 1);
        lsb::fuzz::fail("fuzz_batch", "a batch of another scene was accepted");
    } catch (const lsb::InputError&) {
    }
    return 0;
}
