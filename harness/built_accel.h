#pragma once
/// A structure made from its argument and built over a scene, with its measured build time.
#include <memory>

#include "core/accel.h"
#include "harness/registry.h"

namespace lsb {

struct BuiltAccel {
    AccelSpec spec;
    std::unique_ptr<Accel> accel;
    double build_s = 0;  ///< wall clock of build(), in the pinned thread arena
};

BuiltAccel build_timed(const AccelSpec& spec, const Scene& scene, const BuildOptions& options);

/// "N=9,d=3" from "linespace:N=9,d=3" (empty for structures without keys).
std::string params_of(const AccelSpec& spec);

}  // namespace lsb
