#pragma once
/// The one way every command builds a structure: record's tracer, verify's reference and
/// structures, bench, sweep and render alike.
#include <cstdint>
#include <memory>
#include <string>

#include "core/accel.h"
#include "harness/registry.h"

namespace lsb {

struct BuiltAccel {
    AccelSpec spec;
    std::unique_ptr<Accel> accel;
    double build_s = 0;  ///< wall clock of build(), in the pinned thread arena
};

/// Makes the structure from its argument and builds it over the scene in an arena of
/// `options.threads` threads, timed. The memory budget (0: default_memory_budget()) is handed
/// to the build, which refuses before it allocates, and checked again on the finished
/// structure for any that cannot estimate ahead. The process's peak RSS is reset first, so
/// that peak_rss_bytes() afterwards is this structure's (plus what was already resident).
/// Throws InputError when the structure is refused.
BuiltAccel build_structure(const AccelSpec& spec, const Scene& scene, const BuildOptions& options);

/// The default memory budget: half of the machine's physical memory.
std::uint64_t default_memory_budget();

/// "N=9,d=3" from "linespace:N=9,d=3" (empty for structures without keys).
std::string params_of(const AccelSpec& spec);

/// The process's peak resident set size (VmHWM, else ru_maxrss), in bytes.
std::uint64_t peak_rss_bytes();
/// Resets the peak to the current RSS (Linux /proc/self/clear_refs). Harmless where unsupported.
void reset_peak_rss();

}  // namespace lsb
