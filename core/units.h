#pragma once
/// The one way lsbench writes a size for people: binary units (KiB, MiB, GiB = 2^10, 2^20,
/// 2^30 bytes) with three significant digits; CSV columns keep exact bytes.
#include <cstdint>
#include <cstdio>
#include <string>

namespace lsb {

inline std::string format_bytes(std::uint64_t bytes) {
    static const char* const kUnits[] = {"bytes", "KiB", "MiB", "GiB", "TiB"};
    double v = double(bytes);
    int unit = 0;
    while (v >= 1024.0 && unit < 4) {
        v /= 1024.0;
        ++unit;
    }
    char out[32];
    if (unit == 0) std::snprintf(out, sizeof out, "%llu bytes", static_cast<unsigned long long>(bytes));
    else std::snprintf(out, sizeof out, v < 10 ? "%.2f %s" : (v < 100 ? "%.1f %s" : "%.0f %s"), v, kUnits[unit]);
    return out;
}

}  // namespace lsb
