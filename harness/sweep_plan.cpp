#include "harness/sweep_plan.h"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <fstream>
#include <map>

#include "core/error.h"
#include "core/scene.h"
#include "harness/results_csv.h"
#include "io/scene_loader.h"

namespace lsb {
namespace {

const std::vector<std::string> kRequired = {"scene", "accel", "batches", "res", "bounces", "view"};
const std::vector<std::string> kOptional = {"lights", "memory_budget", "threads", "cache", "order"};

std::string trim(const std::string& s) {
    const auto b = s.find_first_not_of(" \t\r");
    if (b == std::string::npos) return {};
    return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

std::string joined(const std::vector<std::string>& items) {
    std::string out;
    for (const auto& i : items) out += (out.empty() ? "" : ", ") + i;
    return out;
}

/// Reads the plan's lines and says where a problem is.
class PlanReader {
public:
    PlanReader(std::istream& in, std::string name) : in_(in), name_(std::move(name)) {}

    /// The next line that is not blank or a comment; false at the end.
    bool next(std::vector<std::string>& fields) {
        std::string text;
        while (std::getline(in_, text)) {
            ++line_;
            const std::string t = trim(text);
            if (t.empty() || t[0] == '#') continue;
            fields = split_csv_line(text);
            for (auto& f : fields) f = trim(f);
            return true;
        }
        return false;
    }
    int line() const { return line_; }
    [[noreturn]] void fail(const std::string& what) const {
        throw InputError(fmt::format("plan {} line {}: {}", name_, line_, what));
    }
    int integer(const std::string& column, const std::string& text, int lo, int hi) const {
        int v = 0;
        const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
        if (text.empty() || ec != std::errc() || end != text.data() + text.size())
            fail(fmt::format("{} '{}' is not a whole number", column, text));
        if (v < lo || v > hi) fail(fmt::format("{} {} is out of range ({}..{})", column, v, lo, hi));
        return v;
    }
    /// Bytes, optionally with a K, M or G suffix (powers of 1024); empty or 0: no override.
    std::uint64_t bytes(const std::string& text) const {
        if (text.empty()) return 0;
        std::uint64_t v = 0;
        const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
        const std::string suffix(end, text.data() + text.size());
        const std::map<std::string, int> shifts = {{"", 0}, {"K", 10}, {"M", 20}, {"G", 30}};
        const auto shift = shifts.find(suffix);
        if (ec != std::errc() || end == text.data() || shift == shifts.end() || v > (~0ull >> shift->second))
            fail(fmt::format("memory_budget '{}' is not a byte count (e.g. 1000000, 512M, 2G)", text));
        return v << shift->second;
    }

private:
    std::istream& in_;
    std::string name_;
    int line_ = 0;
};

std::vector<BatchKind> parse_batches(const PlanReader& r, const std::string& text, int bounces) {
    std::vector<BatchKind> kinds;
    if (text == "all") {
        kinds.push_back(BatchKind::primary);
        for (int k = 1; k <= bounces; ++k) kinds.push_back(bounce_kind(k));
        kinds.push_back(BatchKind::shadow);
        return kinds;
    }
    std::string rest = text;
    while (true) {
        const auto semi = rest.find(';');
        const std::string name = trim(rest.substr(0, semi));
        const auto kind = parse_batch_name(name);
        if (!kind) r.fail(fmt::format("unknown batch '{}' (accepted: all, or a ';' list of primary, bounce1..bounce10, "
                                      "shadow, diffuse1..diffuse10, ao, random)", name));
        if (bounce_of(*kind) > bounces)
            r.fail(fmt::format("batch {} is not recorded with bounces={}", name, bounces));
        if (std::find(kinds.begin(), kinds.end(), *kind) != kinds.end()) r.fail(fmt::format("batch {} twice", name));
        kinds.push_back(*kind);
        if (semi == std::string::npos) break;
        rest = rest.substr(semi + 1);
    }
    return kinds;
}

/// Column name -> position, from the header; fails on an unknown, repeated or missing column.
using PlanColumns = std::map<std::string, std::size_t>;
PlanColumns plan_columns(const PlanReader& reader, const std::vector<std::string>& header) {
    PlanColumns column;
    for (std::size_t i = 0; i < header.size(); ++i) {
        const std::string& c = header[i];
        const bool known = std::find(kRequired.begin(), kRequired.end(), c) != kRequired.end() ||
                           std::find(kOptional.begin(), kOptional.end(), c) != kOptional.end();
        if (!known)
            reader.fail(fmt::format("unknown column '{}' (columns: {}; optional: {})", c, joined(kRequired),
                                    joined(kOptional)));
        if (!column.emplace(c, i).second) reader.fail(fmt::format("column '{}' twice", c));
    }
    for (const auto& c : kRequired)
        if (!column.count(c)) reader.fail(fmt::format("missing column '{}' (columns: {})", c, joined(kRequired)));
    return column;
}

/// The plan row of the reader's current line, every field checked.
PlanRow plan_row(const PlanReader& reader, const PlanColumns& column, const std::vector<std::string>& fields) {
    const auto field = [&](const std::string& c) {
        const auto it = column.find(c);
        return it == column.end() ? std::string() : fields[it->second];
    };
    PlanRow row;
    row.line = reader.line();
    row.scene = field("scene");
    if (row.scene.empty()) reader.fail("empty scene");
    try {
        row.accel = parse_accel_spec(field("accel"));
    } catch (const InputError& e) {
        reader.fail(e.what());
    }
    row.resolution = reader.integer("res", field("res"), 1, 8192);
    row.bounces = reader.integer("bounces", field("bounces"), 0, kMaxBounces);
    row.view = reader.integer("view", field("view"), 0, 1000);
    if (column.count("lights") && !field("lights").empty())
        row.lights = reader.integer("lights", field("lights"), 0, 1000);
    row.memory_budget_bytes = reader.bytes(field("memory_budget"));
    if (column.count("threads") && !field("threads").empty())
        row.threads = reader.integer("threads", field("threads"), 1, 1024);
    if (!field("cache").empty()) {
        try {
            row.cache = parse_cache_state(field("cache"));
        } catch (const InputError& e) {
            reader.fail(e.what());
        }
    }
    if (row.cache == CacheState::cold && row.threads > 1)
        reader.fail(fmt::format("cache cold times one thread; the row asks for threads {}", row.threads));
    if (!field("order").empty()) {
        try {
            row.order = parse_ray_order(field("order"));
        } catch (const InputError& e) {
            reader.fail(e.what());
        }
    }
    row.batches = parse_batches(reader, field("batches"), row.bounces);
    return row;
}

/// Fails when a batch of `row` repeats an earlier row's results.csv key (scene, structure,
/// batch, view, threads); `first_line` remembers the line of every key so far.
void check_new_keys(const PlanReader& reader, const PlanRow& row, std::map<std::string, int>& first_line) {
    for (BatchKind kind : row.batches) {
        const std::string key =
            fmt::format("{} {} {} {} {} {} {}", row.scene, row.accel.canonical(), batch_name(kind), row.view, row.threads,
                        cache_state_name(row.cache), row.order ? ray_order_name(*row.order) : "");
        const auto [it, fresh] = first_line.emplace(key, row.line);
        if (!fresh)
            reader.fail(fmt::format("{} {} batch {} view {}{}{}{} is already on line {} (results are keyed by scene, "
                                    "structure, batch, view, threads, cache and order: use another --out for another "
                                    "resolution)",
                                    row.scene, row.accel.canonical(), batch_name(kind), row.view,
                                    row.threads ? fmt::format(" threads {}", row.threads) : std::string(),
                                    row.cache == CacheState::cold ? " cold" : "",
                                    row.order ? " order " + ray_order_name(*row.order) : std::string(), it->second));
    }
}

}  // namespace

std::vector<PlanRow> parse_plan(std::istream& in, const std::string& name) {
    PlanReader reader(in, name);
    std::vector<std::string> header, fields;
    if (!reader.next(header)) throw InputError(fmt::format("plan {} is empty (it needs a header line)", name));
    const PlanColumns column = plan_columns(reader, header);
    std::vector<PlanRow> rows;
    std::map<std::string, int> first_line;
    while (reader.next(fields)) {
        if (fields.size() != header.size())
            reader.fail(fmt::format("{} fields, the header has {} (quote a structure with commas: "
                                    "\"linespace:N=9,d=3\")", fields.size(), header.size()));
        PlanRow row = plan_row(reader, column, fields);
        check_new_keys(reader, row, first_line);
        rows.push_back(std::move(row));
    }
    if (rows.empty()) throw InputError(fmt::format("plan {} has a header but no rows", name));
    return rows;
}

std::vector<PlanRow> read_plan(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw InputError(fmt::format("cannot read plan '{}'", path));
    return parse_plan(in, path);
}

std::string ray_folder_name(const PlanRow& row) {
    std::string tag;
    // A path: stem plus a hash of the path. A generated scene's dots (sparse:0.25) are no path's.
    if (row.scene.find_first_of("/.") != std::string::npos && !is_generated_scene(row.scene)) {
        const auto slash = row.scene.find_last_of('/');
        const std::string file = slash == std::string::npos ? row.scene : row.scene.substr(slash + 1);
        tag = fmt::format("{}-{:08x}", file.substr(0, file.find('.')),
                          std::uint32_t(fnv1a64(row.scene.data(), row.scene.size())));
    } else {
        tag = row.scene;
    }
    for (char& c : tag)
        if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') c = '_';
    std::string name = fmt::format("{}-r{}-b{}-v{}", tag, row.resolution, row.bounces, row.view);
    if (row.lights != 3) name += fmt::format("-l{}", row.lights);
    const RecordConfig c = plan_record_config(row);
    if (c.workload != Workload::paper) name += fmt::format("-d{}", c.diffuse_bounces);
    return name;
}

RecordConfig plan_record_config(const PlanRow& row) {
    RecordConfig c;
    c.resolution = row.resolution;
    c.bounces = row.bounces;
    c.lights = row.lights;
    c.view = row.view;
    int diffuse = 0;
    bool incoherent = false;
    for (BatchKind k : row.batches) {
        diffuse = std::max(diffuse, diffuse_of(k));
        incoherent |= !is_paper_kind(k);
    }
    c.workload = incoherent ? Workload::all : Workload::paper;
    c.diffuse_bounces = std::max(1, diffuse);
    return c;
}

std::vector<BatchKind> recorded_kinds(const RecordConfig& c) {
    std::vector<BatchKind> kinds{BatchKind::primary};
    if (c.workload != Workload::diffuse) {
        for (int k = 1; k <= c.bounces; ++k) kinds.push_back(bounce_kind(k));
        kinds.push_back(BatchKind::shadow);
    }
    if (c.workload != Workload::paper) {
        for (int k = 1; k <= c.diffuse_bounces; ++k) kinds.push_back(diffuse_kind(k));
        kinds.push_back(BatchKind::ao);
        kinds.push_back(BatchKind::random);
    }
    return kinds;
}

}  // namespace lsb
