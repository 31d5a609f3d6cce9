#pragma once
/// Bad input from the user (files, arguments, parameters): lsbench prints the message on one
/// line and exits with status 2.
#include <stdexcept>
#include <string>

namespace lsb {

struct InputError : std::runtime_error {
    explicit InputError(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace lsb
