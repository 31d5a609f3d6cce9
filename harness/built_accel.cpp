#include "harness/built_accel.h"

#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <fstream>

#include "core/error.h"
#include "core/units.h"
#include "harness/trace.h"

namespace lsb {

BuiltAccel build_structure(const AccelSpec& spec, const Scene& scene, const BuildOptions& options) {
    BuildOptions resolved = options;
    if (resolved.memory_budget_bytes == 0) resolved.memory_budget_bytes = default_memory_budget();
    reset_peak_rss();
    BuiltAccel out{spec, make_accel(spec), 0};
    const auto t0 = std::chrono::steady_clock::now();
    build_accel(*out.accel, scene, resolved);
    out.build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const std::uint64_t bytes = out.accel->memory().total();
    if (bytes > resolved.memory_budget_bytes)
        throw InputError(spec.canonical() + " holds " + format_bytes(bytes) + ", above the memory budget of " +
                         format_bytes(resolved.memory_budget_bytes));
    return out;
}

std::uint64_t default_memory_budget() {
    const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
    if (pages <= 0 || page <= 0) return 8ull << 30;
    return std::uint64_t(pages) * std::uint64_t(page) / 2;
}

std::string params_of(const AccelSpec& spec) {
    const std::string c = spec.canonical();
    const auto colon = c.find(':');
    return colon == std::string::npos ? std::string() : c.substr(colon + 1);
}

std::uint64_t peak_rss_bytes() {
    std::ifstream status("/proc/self/status");
    std::string line;
    while (std::getline(status, line))
        if (line.rfind("VmHWM:", 0) == 0) return std::stoull(line.substr(6)) * 1024;  // "VmHWM:  1234 kB"
    rusage usage{};
    ::getrusage(RUSAGE_SELF, &usage);
    return std::uint64_t(usage.ru_maxrss) * 1024;  // kilobytes on Linux
}

void reset_peak_rss() {
    std::ofstream clear("/proc/self/clear_refs");
    clear << "5";  // "reset the peak resident set size to the current RSS" (proc(5))
}

}  // namespace lsb
