// libFuzzer target: the ray batch reader. read_batch takes a path, so every input is written
// to one temporary file (in /dev/shm when there is one). The custom mutator repairs the two
// CRC-32s of most mutants: without it nearly every input would stop at the header checksum
// and the checks behind it (version, kind, count against the size, payload) would go unfuzzed.
#include <fcntl.h>
#include <unistd.h>
#include <zlib.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

#include "core/error.h"
#include "rays/batch_file.h"
#include "tests/fuzz/fuzz_check.h"

extern "C" std::size_t LLVMFuzzerMutate(std::uint8_t* data, std::size_t size, std::size_t max_size);

namespace {

std::string temp_path;

void remove_temp_file() { ::unlink(temp_path.c_str()); }

std::uint32_t crc_of(const std::uint8_t* p, std::size_t n) {
    return std::uint32_t(crc32(crc32(0L, Z_NULL, 0), p, uInt(n)));
}

void write_input(const std::uint8_t* data, std::size_t size) {
    const int fd = ::open(temp_path.c_str(), O_WRONLY | O_TRUNC);
    if (fd < 0) lsb::fuzz::fail("fuzz_batch", "cannot open the temporary file");
    std::size_t done = 0;
    while (done < size) {
        const ssize_t n = ::write(fd, data + done, size - done);
        if (n <= 0) lsb::fuzz::fail("fuzz_batch", "cannot write the temporary file");
        done += std::size_t(n);
    }
    ::close(fd);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    const char* dir = ::access("/dev/shm", W_OK) == 0 ? "/dev/shm" : (std::getenv("TMPDIR") ? std::getenv("TMPDIR") : "/tmp");
    std::string pattern = std::string(dir) + "/lsb_fuzz_batch_XXXXXX";
    const int fd = ::mkstemp(pattern.data());
    if (fd < 0) lsb::fuzz::fail("fuzz_batch", "cannot create a temporary file");
    ::close(fd);
    temp_path = pattern;
    std::atexit(remove_temp_file);
    return 0;
}

extern "C" std::size_t LLVMFuzzerCustomMutator(std::uint8_t* data, std::size_t size, std::size_t max_size,
                                               unsigned int seed) {
    size = LLVMFuzzerMutate(data, size, max_size);
    constexpr std::size_t kHeader = sizeof(lsb::BatchHeader);
    if (size < kHeader || seed % 8 == 0) return size;  // an eighth keep whatever checksums they have
    if (seed % 8 != 1) {
        const std::uint32_t payload = crc_of(data + kHeader, size - kHeader);
        std::memcpy(data + offsetof(lsb::BatchHeader, payload_crc), &payload, 4);
    }
    const std::uint32_t header = crc_of(data, offsetof(lsb::BatchHeader, header_crc));
    std::memcpy(data + offsetof(lsb::BatchHeader, header_crc), &header, 4);
    return size;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    write_input(data, size);
    std::uint64_t header_count = 0;
    try {
        header_count = lsb::read_batch_header(temp_path).count;
    } catch (const lsb::InputError&) {
        return 0;
    }
    try {
        const lsb::RayBatch batch = lsb::read_batch(temp_path);
        if (batch.rays.size() != header_count || sizeof(lsb::BatchHeader) + header_count * sizeof(lsb::Ray) != size)
            lsb::fuzz::fail("fuzz_batch", "read_batch returned another ray count than the header and size say");
        // The same file checked against another scene must be refused, never read.
        lsb::read_batch(temp_path, batch.scene_hash ^ 1);
        lsb::fuzz::fail("fuzz_batch", "a batch of another scene was accepted");
    } catch (const lsb::InputError&) {
    }
    return 0;
}
