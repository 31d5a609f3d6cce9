#include "harness/registry.h"

#include <fmt/format.h>

#include <charconv>
#include <stdexcept>
#include <vector>

#include "baselines/bruteforce_accel.h"
#include "baselines/embree_accel.h"
#include "baselines/grid_accel.h"
#include "baselines/octree_accel.h"
#include "core/error.h"
#include "linespace/linespace_accel.h"

namespace lsb {
namespace {

struct ParamDef {
    std::string key;
    int min, max, def;
    std::string help;
    /// false: a key that extends the paper's structure, left out of the canonical form at its
    /// default, so the paper's structure keeps its name (and results their params column).
    bool named_at_default = true;
    /// Non-empty: the value is one of these names, held as its index (min 0, max size - 1).
    std::vector<std::string> choices = {};

    std::string value_name(int v) const { return choices.empty() ? std::to_string(v) : choices[std::size_t(v)]; }
    std::string accepted() const {
        if (choices.empty()) return fmt::format("{}={}..{}", key, min, max);
        std::string names;
        for (const auto& c : choices) names += (names.empty() ? "" : "|") + c;
        return key + "=" + names;
    }
};

/// A key whose value is one of `names` (the first is the default unless `def` says otherwise).
ParamDef choice(std::string key, std::vector<std::string> names, int def, std::string help, bool named_at_default) {
    const int max = int(names.size()) - 1;
    return {std::move(key), 0, max, def, std::move(help), named_at_default, std::move(names)};
}

struct StructureDef {
    std::string name;
    std::vector<ParamDef> params;
    std::string help;
    AccelFactory make;
};

NTreeAccelConfig ntree_config(const std::map<std::string, int>& p, bool with_linespace) {
    NTreeAccelConfig c;
    c.n = p.at("N");
    c.max_depth = p.at("d");
    c.max_leaf_prims = std::uint32_t(p.at("leaf"));
    c.dense = p.at("dense") != 0;
    c.expand = p.at("expand") != 0;
    c.auto_params = p.at("auto") != 0;
    c.packet = p.at("packet");
    c.with_linespace = with_linespace;
    c.spec = AccelSpec{with_linespace ? "linespace" : "ntree", p}.canonical();
    if (with_linespace) {
        c.share_percent = p.at("share");
        c.mode = LineSpaceMode(p.at("mode"));
        c.table_resolution = p.at("M");
        c.approx_depth = p.at("approx");
        c.packet_lookup = PacketLookup(p.at("lookup"));
        c.counting = p.at("count") != 0;
    }
    return c;
}

/// The keys the N-tree and the line space share, in the order both declare them: the tree's
/// shape first, then how it is walked (the line space's own keys go between the two).
const std::vector<ParamDef> kTreeKeys = {
    {"N", kNTreeMinN, kNTreeMaxN, 8, "children per axis"},
    {"d", kNTreeMinDepth, kNTreeMaxDepth, 3, "maximum depth"},
    {"leaf", 1, kMaxNTreeLeaf, int(kDefaultMaxLeafPrims), "split nodes holding more primitives", false},
    {"dense", 0, 1, 0, "1: every inner node stores all N^3 child records, as the paper's N-tree", false}};

const ParamDef kExpandKey = {
    "expand", 0, 1, 0,
    "1: cell expansion: an empty cell stores the all-empty box around it, and a walk jumps to the box's exit "
    "where the box reaches 2+ cells ahead", false};

const ParamDef kAutoKey = {
    "auto", 0, 1, 0,
    "1: N and the leaves chosen by the cost model at build time: every N from 4 to N priced on a sample, "
    "nodes split while it pays, d a cap (try N=12,d=6)", false};

const ParamDef kPacketKey = {
    "packet", 0, 64, 0,
    "8: packets of 8 consecutive rays walk the tree together, slice by slice (plain tree and mode=paper); "
    "64: 64 consecutive rays (an 8x8 tile with --order tile8) walk as one frustum, in packets of 8 where they "
    "spread; 0 = one ray at a time", false};

const std::vector<ParamDef> kWalkKeys = {kExpandKey, kAutoKey, kPacketKey};

/// The line space's own keys, between the tree's and the walk's.
const std::vector<ParamDef> kLineSpaceKeys = {
    {"share", 0, kMaxLineSpaceShare, 0,
     "mode=paper: line spaces only where they pay most, within this % of the tree's bytes; 0 = every inner node",
     false},
    choice("mode", {kLineSpaceModeNames[0], kLineSpaceModeNames[1]}, 0,
           "paper: a line space per inner node, looked up at entry; table: one shared shaft table, looked up "
           "at entry and for the rest of a walk",
           false),
    {"M", 0, kNTreeMaxN, 0, "mode=table: patches per face side, 2..N; 0 = the largest within 10 % of the tree", false},
    {"count", 0, 1, 0,
     "1: the counting line space (counters per shaft, a dense tree), updated in place by lsbench update", false},
    {"approx", 0, kNTreeMaxDepth, 0,
     "mode=paper: any-hit answered from the line-space bits from this depth on, no primitive test below "
     "(approximate shadows; closest hit refused); 0 = exact",
     false}};

/// The line space's last key: how a packet asks it.
const ParamDef kLookupKey = choice("lookup", {kPacketLookupNames[0], kPacketLookupNames[1], kPacketLookupNames[2]}, 0,
                                   "with packet=8 or 64: ray: each ray looks up its own shaft; packet: the rays' shafts in "
                                   "lanes, one lookup where they are one shaft; tile (packet=64): one test of the shafts "
                                   "the tile's frustum crosses, then as packet",
                                   false);

/// The keys of `parts` one after another.
std::vector<ParamDef> joined(std::initializer_list<std::vector<ParamDef>> parts) {
    std::vector<ParamDef> out;
    for (const auto& part : parts) out.insert(out.end(), part.begin(), part.end());
    return out;
}

/// Not const only so that a test build can replace a factory (replace_structure_factory).
std::vector<StructureDef>& structures() {
    static std::vector<StructureDef> defs = {
        {"embree",
         {choice("mode",
                 {kEmbreeModeNames[0], kEmbreeModeNames[1], kEmbreeModeNames[2], kEmbreeModeNames[3],
                  kEmbreeModeNames[4]},
                 0,
                 "single: rtcIntersect1 per ray; packetW: rtcIntersectW on W consecutive rays (the widths native to "
                 "the pinned ISA); stream: rtcIntersect1M on a chunk, told its coherence",
                 false),
          {"refit", 0, 1, 0, "1: geometry built for refitting, refit by lsbench update", false},
          {"coherent", 0, 1, 0,
           "1: single rays and packets are told each batch's coherence in their context (COHERENT for primary, "
           "bounceK and shadow rays, else INCOHERENT), as a stream always is",
           false}},
         "Embree 3 BVH, single-ray queries, or packets (the pinned ISA's widths) or streams",
         [](auto& p) {
             return make_embree_accel(EmbreeMode(p.at("mode")), p.at("refit") != 0, p.at("coherent") != 0);
         }},
        {"grid", {{"res", 0, kMaxGridRes, 0, "cells per axis, 0 = from the primitive count"}}, "uniform grid, 3D-DDA",
         [](auto& p) { return make_grid_accel(p.at("res")); }},
        {"octree",
         {{"depth", 1, kMaxOctreeDepth, 8, "maximum depth"},
          {"leaf", 1, kMaxOctreeLeaf, 8, "split leaves with more primitives"}},
         "octree, parametric top-down traversal",
         [](auto& p) { return make_octree_accel(p.at("depth"), p.at("leaf")); }},
        {"ntree", joined({kTreeKeys, kWalkKeys}), "N-tree (paper 3.1)",
         [](auto& p) { return make_ntree_accel(ntree_config(p, false)); }},
        {"linespace", joined({kTreeKeys, kLineSpaceKeys, kWalkKeys, {kLookupKey}}),
         "N-tree with line-space skips (paper 3.2-3.4)",
         [](auto& p) { return make_ntree_accel(ntree_config(p, true)); }},
        {"bruteforce", {}, "every primitive per ray (tests, small scenes)", [](auto&) { return make_bruteforce_accel(); }},
    };
    return defs;
}

const StructureDef* find_structure(const std::string& name) {
    for (const auto& s : structures())
        if (s.name == name) return &s;
    return nullptr;
}

std::string keys_of(const StructureDef& s) {
    if (s.params.empty()) return "no keys";
    std::string out;
    for (const auto& p : s.params) out += (out.empty() ? "" : ", ") + p.accepted();
    return out;
}

}  // namespace

std::string AccelSpec::canonical() const {
    std::string out = name;
    char sep = ':';
    const StructureDef* def = find_structure(name);
    if (!def) return out;
    for (const auto& p : def->params) {  // declaration order, as users write them
        if (!p.named_at_default && params.at(p.key) == p.def) continue;
        out += fmt::format("{}{}={}", sep, p.key, p.value_name(params.at(p.key)));
        sep = ',';
    }
    return out;
}

AccelSpec parse_accel_spec(const std::string& text) {
    const auto colon = text.find(':');
    AccelSpec spec;
    spec.name = text.substr(0, colon);
    const StructureDef* def = find_structure(spec.name);
    if (!def) {
        std::string names;
        for (const auto& s : structures()) names += (names.empty() ? "" : ", ") + s.name;
        throw InputError(fmt::format("unknown structure '{}' (accepted: {})", spec.name, names));
    }
    for (const auto& p : def->params) spec.params[p.key] = p.def;
    if (colon == std::string::npos) return spec;

    std::string rest = text.substr(colon + 1);
    std::size_t pos = 0;
    while (pos <= rest.size()) {
        const auto comma = rest.find(',', pos);
        const std::string item = rest.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
        const auto eq = item.find('=');
        const std::string key = item.substr(0, eq);
        const ParamDef* pd = nullptr;
        for (const auto& p : def->params)
            if (p.key == key) pd = &p;
        if (!pd || eq == std::string::npos)
            throw InputError(fmt::format("structure '{}': unknown or malformed key '{}' (accepted: {})", spec.name,
                                         item, keys_of(*def)));
        const std::string value = item.substr(eq + 1);
        int v = -1;
        if (!pd->choices.empty()) {
            for (std::size_t c = 0; c < pd->choices.size(); ++c)
                if (pd->choices[c] == value) v = int(c);
            if (v < 0)
                throw InputError(fmt::format("structure '{}': {}={} is not accepted (accepted: {}, {})", spec.name, key,
                                             value, pd->accepted(), pd->help));
        } else {
            const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), v);
            if (ec != std::errc() || end != value.data() + value.size() || v < pd->min || v > pd->max)
                throw InputError(fmt::format("structure '{}': {}={} is out of range (accepted: {}, {})", spec.name, key,
                                             value, pd->accepted(), pd->help));
        }
        spec.params[key] = v;
        if (comma == std::string::npos) break;
        pos = comma + 1;
    }
    return spec;
}

std::unique_ptr<Accel> make_accel(const AccelSpec& spec) {
    const StructureDef* def = find_structure(spec.name);
    if (!def) throw InputError(fmt::format("unknown structure '{}'", spec.name));
    return def->make(spec.params);
}

std::string accel_help() {
    std::string out;
    for (const auto& s : structures()) out += fmt::format("  {:<11} {} ({})\n", s.name, s.help, keys_of(s));
    return out;
}

std::vector<StructureInfo> structure_infos() {
    std::vector<StructureInfo> out;
    for (const auto& s : structures()) {
        StructureInfo info{s.name, s.help, {}};
        for (const auto& p : s.params) info.keys.push_back({p.key, p.accepted(), p.value_name(p.def), p.help});
        out.push_back(std::move(info));
    }
    return out;
}

namespace {

/// [a-z][a-z0-9_]*, or for a key [A-Za-z][A-Za-z0-9_]* (the N-tree's N).
bool is_name(const std::string& s, bool upper_too) {
    const auto letter = [&](char c) { return (c >= 'a' && c <= 'z') || (upper_too && c >= 'A' && c <= 'Z'); };
    if (s.empty() || !letter(s[0])) return false;
    for (char c : s)
        if (!(letter(c) || (c >= '0' && c <= '9') || c == '_')) return false;
    return true;
}

}  // namespace

void register_structure(const std::string& name, const std::string& help, const std::vector<KeyDef>& keys,
                        AccelFactory factory) {
    if (!is_name(name, false)) throw std::invalid_argument("register_structure: bad name '" + name + "'");
    if (find_structure(name)) throw std::invalid_argument("register_structure: '" + name + "' is taken");
    if (!factory) throw std::invalid_argument("register_structure: '" + name + "' has no factory");
    StructureDef def{name, {}, help, std::move(factory)};
    for (const KeyDef& k : keys) {
        if (!is_name(k.key, true))
            throw std::invalid_argument("register_structure: '" + name + "' has a bad key '" + k.key + "'");
        if (!(k.min <= k.def && k.def <= k.max))
            throw std::invalid_argument("register_structure: key '" + k.key + "' has its default outside its range");
        for (const ParamDef& p : def.params)
            if (p.key == k.key) throw std::invalid_argument("register_structure: key '" + k.key + "' twice");
        def.params.push_back({k.key, k.min, k.max, k.def, k.help});
    }
    structures().push_back(std::move(def));
}

void replace_structure_factory(const std::string& name, AccelFactory factory) {
    for (auto& s : structures())
        if (s.name == name) {
            s.make = std::move(factory);
            return;
        }
    throw std::invalid_argument("replace_structure_factory: no structure '" + name + "'");
}

}  // namespace lsb
