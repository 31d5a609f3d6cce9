// lsbench explain: each 1-thread row of a comparison CSV priced by the cost model
// (harness/cost_model.h) with a calibration of this machine, beside its measured time; the
// bound of a free and perfect skip for every N-tree and grid row; and for every line space
// its ratio over its N-tree, predicted and measured. The calibration never saw these rows.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include "core/error.h"
#include "harness/commands/commands.h"
#include "harness/cost_model.h"
#include "harness/paired_ratio.h"
#include "harness/results_csv.h"

namespace lsb {
namespace {

/// A priced row: what the CSV says, what the model says.
struct Explained {
    CsvRecord row;
    double measured = 0, predicted = 0;
    PartCounts terms{};
    std::optional<double> skip_bound, rest_bound;  ///< ns a perfect node / rest-of-node skip saves
    std::vector<double> rounds;                    ///< round_mrays_per_s
};

double field_number(const CsvRecord& row, const char* column) {
    const auto it = row.find(column);
    return it == row.end() || it->second.empty() ? NAN : std::strtod(it->second.c_str(), nullptr);
}

std::vector<CsvRecord> read_records(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw InputError("cannot read the results CSV '" + path + "'");
    std::string line;
    if (!std::getline(in, line)) throw InputError("'" + path + "' is empty");
    const std::vector<std::string> header = split_csv_line(line);
    std::vector<CsvRecord> rows;
    while (std::getline(in, line)) {
        const std::vector<std::string> f = split_csv_line(line);
        if (f.size() != header.size()) throw InputError("'" + path + "': a row with " + std::to_string(f.size()) +
                                                        " fields under a header of " + std::to_string(header.size()));
        CsvRecord r;
        for (std::size_t i = 0; i < f.size(); ++i) r[header[i]] = f[i];
        rows.push_back(std::move(r));
    }
    return rows;
}

std::optional<Explained> explain_row(const CsvRecord& row, const Calibration& cal) {
    if (row.at("threads") != "1" || row.at("status") != "ok") return std::nullopt;
    const double rate = field_number(row, "mrays_per_s_median");
    const std::optional<PartCounts> counts = part_counts(row);
    if (!counts || !(rate > 0)) return std::nullopt;
    Explained e{row, 1000.0 / rate, predicted_ns(cal, *counts), predicted_terms(cal, *counts), {}, {}, {}};
    const double skippable = field_number(row, "skippable_cells_per_ray");
    if (std::isfinite(skippable)) {
        // A skipped cell or walk start costs what the row's cells and walks cost on average.
        const PartCounts& c = *counts;
        const double per_cell = (e.terms[int(Part::cell)] + e.terms[int(Part::incoherent_cell)]) / c[int(Part::cell)];
        const double per_walk = c[int(Part::walk)] > 0
                                    ? (e.terms[int(Part::walk)] + e.terms[int(Part::incoherent_walk)]) / c[int(Part::walk)]
                                    : 0.0;
        e.skip_bound = skippable * per_cell + field_number(row, "skippable_walks_per_ray") * per_walk;
        e.rest_bound = *e.skip_bound + field_number(row, "tail_cells_per_ray") * per_cell;
    }
    const auto rounds = row.find("round_mrays_per_s");
    if (rounds != row.end() && !rounds->second.empty()) {
        std::stringstream in(rounds->second);
        for (std::string r; std::getline(in, r, ';');) e.rounds.push_back(std::strtod(r.c_str(), nullptr));
    }
    return e;
}

/// The parameters of a line space without its line-space keys: those of its N-tree.
std::string tree_params(const std::string& params) {
    std::string out;
    std::size_t start = 0;
    while (start <= params.size()) {
        const std::size_t end = std::min(params.find(',', start), params.size());
        const std::string kv = params.substr(start, end - start);
        const std::string key = kv.substr(0, kv.find('='));
        if (!kv.empty() && key != "share" && key != "mode" && key != "M" && key != "approx" && key != "count")
            out += (out.empty() ? "" : ",") + kv;
        start = end + 1;
    }
    return out;
}

/// A row's cache state; CSVs written before the cache column are warm.
std::string cache_of(const CsvRecord& r) {
    const auto it = r.find("cache");
    return it == r.end() || it->second.empty() ? "warm" : it->second;
}

/// The batch as printed: "/cold" after a cold row's.
std::string batch_label(const CsvRecord& r) { return r.at("batch") + (cache_of(r) == "cold" ? "/cold" : ""); }

std::string key_of(const CsvRecord& r, const std::string& params) {
    return r.at("scene") + "|" + params + "|" + r.at("batch") + "|" + r.at("view") + "|" + cache_of(r);
}

void print_rows(const std::vector<Explained>& rows) {
    fmt::print("{:<12} {:<26} {:<9} {:>9} {:>9} {:>7}", "scene", "structure", "batch", "ns/ray", "model", "error");
    for (int p = 0; p < kParts; ++p) fmt::print(" {:>8}", kPartNames[p]);
    fmt::print(" {:>9}\n", "skip max");
    for (const Explained& e : rows) {
        const std::string spec = e.row.at("structure") + (e.row.at("params").empty() ? "" : ":" + e.row.at("params"));
        fmt::print("{:<12} {:<26} {:<9} {:>9.1f} {:>9.1f} {:>+6.1f}%", e.row.at("scene"), spec, batch_label(e.row),
                   e.measured, e.predicted, 100.0 * (e.predicted / e.measured - 1.0));
        for (double t : e.terms) fmt::print(" {:>8.1f}", t);
        fmt::print(" {:>9}\n", e.skip_bound ? fmt::format("{:.2f}x", e.measured / (e.measured - *e.skip_bound)) : "-");
    }
}

/// Each line space beside the N-tree of its parameters: measured (paired when timed in the
/// same rounds) and predicted time ratio N-tree / line space.
void print_ratios(const std::vector<Explained>& rows) {
    std::map<std::string, const Explained*> trees;
    for (const Explained& e : rows)
        if (e.row.at("structure") == "ntree") trees[key_of(e.row, e.row.at("params"))] = &e;
    fmt::print("\n{:<12} {:<30} {:<9} {:>10} {:>18} {:>10}\n", "scene", "line space", "batch", "predicted",
               "measured [95 %]", "perfect");
    for (const Explained& e : rows) {
        if (e.row.at("structure") != "linespace") continue;
        const auto t = trees.find(key_of(e.row, tree_params(e.row.at("params"))));
        if (t == trees.end()) continue;
        const Explained& tree = *t->second;
        std::string measured = fmt::format("{:.3f}", tree.measured / e.measured);
        const bool paired = !e.row.at("timing_group").empty() && e.row.at("timing_group") == tree.row.at("timing_group");
        if (paired && e.rounds.size() == tree.rounds.size() && e.rounds.size() >= 6) {
            const RatioInterval r = paired_ratio(e.rounds, tree.rounds);  // rate LS / rate tree = T_tree / T_LS
            if (r.low && r.high) measured = fmt::format("{:.3f} [{:.3f}, {:.3f}]", r.median, *r.low, *r.high);
        }
        const std::string bound = tree.skip_bound ? fmt::format("{:.3f}", tree.measured / (tree.measured - *tree.skip_bound)) : "-";
        fmt::print("{:<12} {:<30} {:<9} {:>10.3f} {:>18} {:>10}\n", e.row.at("scene"), e.row.at("params"), batch_label(e.row),
                   tree.predicted / e.predicted, measured, bound);
    }
}

void write_csv(const std::string& path, const std::vector<Explained>& rows, const Calibration& cal) {
    std::vector<std::string> header = {"scene", "structure", "params", "batch", "view", "rays", "measured_ns", "predicted_ns"};
    for (const char* p : kPartNames) header.push_back(std::string("ns_") + p);
    for (const char* c : {"skip_bound_ns", "rest_bound_ns", "git_sha", "calibration_git_sha", "cpu", "calibration_cpu", "cache"})
        header.push_back(c);
    CsvAppender out(path, fmt::format("{}", fmt::join(header, ",")));
    for (const Explained& e : rows) {
        std::vector<std::string> f;
        for (const char* c : {"scene", "structure", "params", "batch", "view", "rays"}) f.push_back(csv_quote(e.row.at(c)));
        f.push_back(fmt::format("{:.6g}", e.measured));
        f.push_back(fmt::format("{:.6g}", e.predicted));
        for (double t : e.terms) f.push_back(fmt::format("{:.6g}", t));
        f.push_back(e.skip_bound ? fmt::format("{:.6g}", *e.skip_bound) : "");
        f.push_back(e.rest_bound ? fmt::format("{:.6g}", *e.rest_bound) : "");
        for (const std::string& s : {e.row.at("git_sha"), cal.git_sha, e.row.at("cpu"), cal.cpu, cache_of(e.row)})
            f.push_back(csv_quote(s));
        out.append(f);
    }
}

}  // namespace

int run_explain(const ExplainOptions& o) {
    const Calibration cal = read_calibration(o.calibration);
    std::vector<Explained> rows;
    for (const CsvRecord& r : read_records(o.results)) {
        for (const char* c : {"scene", "structure", "params", "batch", "view", "rays", "threads", "status", "git_sha",
                              "cpu", "timing_group"})
            if (!r.count(c)) throw InputError("'" + o.results + "' has no column '" + c + "': not a comparison CSV of this lsbench");
        if (auto e = explain_row(r, cal)) rows.push_back(std::move(*e));
    }
    if (rows.empty())
        throw InputError("'" + o.results + "' has no 1-thread row with the walk's counters and a time to explain");
    fmt::print("explain {}: {} rows, unit costs of {} (calibrated at {} on {})\n", o.results, rows.size(), o.calibration,
               cal.git_sha, cal.cpu);
    print_rows(rows);
    print_ratios(rows);
    if (!o.csv.empty()) write_csv(o.csv, rows, cal);
    return 0;
}

}  // namespace lsb
