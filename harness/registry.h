#pragma once
/// Structure arguments `NAME[:key=value,...]` to structures (HARNESS.md, "Structures").
#include <map>
#include <memory>
#include <string>

#include "core/accel.h"

namespace lsb {

struct AccelSpec {
    std::string name;
    std::map<std::string, int> params;  ///< every key of the structure, defaults filled in
    std::string canonical() const;      ///< name:key=value,... in key order
};

/// Parses and validates a structure argument. Throws InputError naming what is accepted.
AccelSpec parse_accel_spec(const std::string& text);
std::unique_ptr<Accel> make_accel(const AccelSpec& spec);
/// One line per structure with its keys and ranges, for --help and error messages.
std::string accel_help();

}  // namespace lsb
