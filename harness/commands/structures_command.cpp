// lsbench structures: every structure of the registry with its keys (accepted values, default,
// whether the canonical name writes the key at its default) as text, or as JSON with --json, so
// that scripts read these facts from the registry instead of copying them (scripts/lsb/registry.py).
#include <fmt/format.h>

#include <string>

#include "harness/commands/commands.h"
#include "harness/registry.h"

namespace lsb {
namespace {

/// `text` as a JSON string literal: quotes, backslashes and control characters escaped.
std::string json_string(const std::string& text) {
    std::string out = "\"";
    for (const char c : text) {
        if (c == '"' || c == '\\') {
            out += '\\';
            out += c;
        } else if (static_cast<unsigned char>(c) < 0x20) {
            out += fmt::format("\\u{:04x}", int(c));
        } else {
            out += c;
        }
    }
    return out + "\"";
}

/// Whether the canonical name of the structure at its defaults names `key`: the keys of the
/// paper's structure do, the extensions (named_at_default = false) do not.
bool named_at_default(const std::string& structure, const std::string& key) {
    const std::string canonical = parse_accel_spec(structure).canonical();  // name:key=value,...
    for (std::size_t pos = canonical.find(':'); pos != std::string::npos;) {
        const std::size_t eq = canonical.find('=', pos + 1);
        if (eq != std::string::npos && canonical.compare(pos + 1, eq - pos - 1, key) == 0) return true;
        pos = canonical.find(',', pos + 1);
    }
    return false;
}

std::string structure_json(const StructureInfo& s) {
    std::string keys;
    for (const auto& k : s.keys)
        keys += fmt::format("{}\n      {{\"key\": {}, \"accepted\": {}, \"default\": {}, \"canonical\": {}, \"help\": {}}}",
                            keys.empty() ? "" : ",", json_string(k.key), json_string(k.accepted),
                            json_string(k.default_value), named_at_default(s.name, k.key) ? "true" : "false",
                            json_string(k.help));
    return fmt::format("    {{\"name\": {}, \"help\": {}, \"keys\": [{}{}]}}", json_string(s.name), json_string(s.help),
                       keys, keys.empty() ? "" : "\n    ");
}

}  // namespace

int run_structures(const StructuresOptions& o) {
    const std::vector<StructureInfo> infos = structure_infos();
    if (!o.json) {
        for (const auto& s : infos) {
            fmt::print("{}: {}\n", s.name, s.help);
            for (const auto& k : s.keys)
                fmt::print("  {:<24} default {}{}: {}\n", k.accepted, k.default_value,
                           named_at_default(s.name, k.key) ? "" : " (left out of the name at its default)", k.help);
        }
        return 0;
    }
    std::string body;
    for (const auto& s : infos) body += (body.empty() ? "" : ",\n") + structure_json(s);
    fmt::print("{{\"structures\": [\n{}\n]}}\n", body);
    return 0;
}

}  // namespace lsb
