#include "harness/built_accel.h"

#include <chrono>

#include "harness/trace.h"

namespace lsb {

BuiltAccel build_timed(const AccelSpec& spec, const Scene& scene, const BuildOptions& options) {
    BuiltAccel out{spec, make_accel(spec), 0};
    const auto t0 = std::chrono::steady_clock::now();
    build_accel(*out.accel, scene, options);
    out.build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
}

std::string params_of(const AccelSpec& spec) {
    const std::string c = spec.canonical();
    const auto colon = c.find(':');
    return colon == std::string::npos ? std::string() : c.substr(colon + 1);
}

}  // namespace lsb
