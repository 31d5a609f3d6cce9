// libFuzzer target: the OBJ reader (tinyobjloader underneath, plus our face and index checks).
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.h"
#include "io/obj_reader.h"
#include "tests/fuzz/fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string file(reinterpret_cast<const char*>(data), size);
    try {
        lsb::fuzz::check_accepted_mesh("fuzz_obj", lsb::read_obj(file, "fuzz.obj"));
    } catch (const lsb::InputError&) {
    }
    return 0;
}
