// libFuzzer target: the own PLY reader (ASCII and binary bodies) on arbitrary bytes.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/error.h"
#include "io/ply_reader.h"
#include "tests/fuzz/fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view file(reinterpret_cast<const char*>(data), size);
    try {
        lsb::fuzz::check_accepted_mesh("fuzz_ply", lsb::read_ply(file, "fuzz.ply"));
    } catch (const lsb::InputError&) {
        // refused with a message: the expected way to fail
    }
    return 0;
}
