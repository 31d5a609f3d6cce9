#pragma once
/// The memory budget every structure honours (BuildOptions::memory_budget_bytes): one message
/// for a build refused over it, with the estimate and what it is made of; and the capacity a
/// structure that grows in place gives back.
#include <cstdint>
#include <string>

#include "core/error.h"
#include "core/units.h"

namespace lsb {

/// Gives back a vector's capacity once it is more than a quarter over its size (growth by an
/// update in place), so that the bytes a structure reports stay near what it holds.
template <class Vector>
void trim_capacity(Vector& v) {
    if (4 * v.capacity() > 5 * v.size()) v.shrink_to_fit();
}

/// "structure 'S' needs at least X (parts) but the memory budget is Y (B bytes)".
inline InputError over_budget(const std::string& structure, std::uint64_t needed, const std::string& parts,
                              std::uint64_t budget) {
    return InputError("structure '" + structure + "' needs at least " + format_bytes(needed) +
                      (parts.empty() ? "" : " (" + parts + ")") + " but the memory budget is " + format_bytes(budget) +
                      (budget >= 1024 ? " (" + std::to_string(budget) + " bytes)" : ""));
}

}  // namespace lsb
