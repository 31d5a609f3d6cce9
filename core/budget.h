#pragma once
/// The memory budget every structure honours (BuildOptions::memory_budget_bytes): one message
/// for a build refused over it, with the estimate and what it is made of.
#include <cstdint>
#include <string>

#include "core/error.h"
#include "core/units.h"

namespace lsb {

/// "structure 'S' needs at least X (parts) but the memory budget is Y (B bytes)".
inline InputError over_budget(const std::string& structure, std::uint64_t needed, const std::string& parts,
                              std::uint64_t budget) {
    return InputError("structure '" + structure + "' needs at least " + format_bytes(needed) +
                      (parts.empty() ? "" : " (" + parts + ")") + " but the memory budget is " + format_bytes(budget) +
                      (budget >= 1024 ? " (" + std::to_string(budget) + " bytes)" : ""));
}

}  // namespace lsb
