#pragma once
/// Structure arguments `NAME[:key=value,...]` to structures (HARNESS.md, "Structures").
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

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

/// A key as the registry declares it: `accepted` as in messages ("N=2..16", "mode=paper|table"),
/// its default's value name and its help. The registry is the one home of these facts; the
/// README and HARNESS.md are checked against it (tests/test_registry_docs.cpp).
struct StructureKey {
    std::string key, accepted, default_value, help;
};
struct StructureInfo {
    std::string name, help;
    std::vector<StructureKey> keys;  ///< declaration order
};
std::vector<StructureInfo> structure_infos();

/// What makes a structure from its parameters (every key, defaults filled in).
using AccelFactory = std::function<std::unique_ptr<Accel>(const std::map<std::string, int>&)>;
/// An integer key of a structure registered by register_structure: [min, max], default `def`.
struct KeyDef {
    std::string key;
    int min = 0, max = 0, def = 0;
    std::string help;
};
/// The public entry point for a structure built outside lsbench (examples/bvh2, on the
/// installed package): from now on `name[:key=value,...]` is accepted by every command,
/// listed by --help and made by `factory`. Call it before lsbench_main (harness/cli.h).
/// Throws std::invalid_argument for a name taken or not [a-z][a-z0-9_]*, or a bad key.
void register_structure(const std::string& name, const std::string& help, const std::vector<KeyDef>& keys,
                        AccelFactory factory);
/// For test builds only (tests/support/faulty_lsbench.cpp): from now on, make_accel builds
/// structure `name` with `factory`; its keys, ranges and help stay. lsbench never calls it.
/// Throws std::invalid_argument for a name the registry does not have.
void replace_structure_factory(const std::string& name, AccelFactory factory);

}  // namespace lsb
