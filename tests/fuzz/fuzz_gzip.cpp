// libFuzzer target: gunzip, the in-memory half of read_scene_file (".gz" scene files).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/error.h"
#include "io/gzip_file.h"
#include "tests/fuzz/fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view compressed(reinterpret_cast<const char*>(data), size);
    try {
        const std::string out = lsb::gunzip(compressed, "fuzz.gz");
        // Deflate expands at most 1032:1 (plus a member header per 18 bytes): more is a bug.
        if (out.size() > std::uint64_t(size) * 1032 + 1032) lsb::fuzz::fail("fuzz_gzip", "output larger than deflate allows");
    } catch (const lsb::InputError&) {
    }
    return 0;
}
