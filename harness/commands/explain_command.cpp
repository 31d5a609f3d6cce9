// lsbench explain: each 1-thread row of a comparison CSV priced by the cost model
// (harness/cost_model.h) with a calibration of this machine, beside its measured time; the
// bound of a free and perfect skip for every N-tree and grid row; and for every line space
// its ratio over its N-tree, predicted and measured; with --what-if, all of it again with some
// unit costs scaled (a faster leaf stage, a cheaper walk). The calibration never saw these rows.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <tuple>

#include "core/error.h"
#include "harness/commands/commands.h"
#include "harness/cost_model.h"
#include "harness/paired_ratio.h"
#include "harness/results_csv.h"

namespace lsb {
namespace {

/// A priced row: what the CSV says, what the model says, and what it says under the what-if.
struct Explained {
    CsvRecord row;
    double measured = 0, predicted = 0;
    PartCounts terms{};
    std::optional<double> skip_bound, rest_bound;  ///< ns a perfect node / rest-of-node skip saves
    std::vector<double> rounds;                    ///< round_mrays_per_s
    double what_if = 0;                            ///< predicted ns with the what-if's unit costs
    std::optional<double> what_if_skip;            ///< ns a perfect node skip saves under them
    /// The row's time under the what-if: measured, scaled as the model's prediction scales.
    double what_if_time() const { return measured * what_if / predicted; }
};

/// ns a perfect node skip and a perfect rest-of-node skip save: a skipped cell or walk start costs
/// what the row's cells and walks cost on average (terms: the priced parts). None without counts.
std::pair<std::optional<double>, std::optional<double>> skip_savings(const CsvRecord& row, const PartCounts& c,
                                                                     const PartCounts& terms);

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

std::pair<std::optional<double>, std::optional<double>> skip_savings(const CsvRecord& row, const PartCounts& c,
                                                                     const PartCounts& terms) {
    const double skippable = field_number(row, "skippable_cells_per_ray");
    if (!std::isfinite(skippable)) return {};
    const double per_cell = (terms[int(Part::cell)] + terms[int(Part::incoherent_cell)]) / c[int(Part::cell)];
    const double per_walk =
        c[int(Part::walk)] > 0 ? (terms[int(Part::walk)] + terms[int(Part::incoherent_walk)]) / c[int(Part::walk)] : 0.0;
    const double skip = skippable * per_cell + field_number(row, "skippable_walks_per_ray") * per_walk;
    return {skip, skip + field_number(row, "tail_cells_per_ray") * per_cell};
}

std::optional<Explained> explain_row(const CsvRecord& row, const Calibration& cal, const Calibration& what_if) {
    if (row.at("threads") != "1" || row.at("status") != "ok") return std::nullopt;
    const double rate = field_number(row, "mrays_per_s_median");
    const std::optional<PartCounts> counts = part_counts(row);
    if (!counts || !(rate > 0)) return std::nullopt;
    Explained e{row, 1000.0 / rate, predicted_ns(cal, *counts), predicted_terms(cal, *counts), {}, {}, {}, {}, {}};
    std::tie(e.skip_bound, e.rest_bound) = skip_savings(row, *counts, e.terms);
    e.what_if = predicted_ns(what_if, *counts);
    e.what_if_skip = skip_savings(row, *counts, predicted_terms(what_if, *counts)).first;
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

/// "1.14x": a time over the time left by a saving; "-" without one.
std::string bound_text(double time, const std::optional<double>& saved) {
    return saved ? fmt::format("{:.3f}", time / (time - *saved)) : "-";
}

/// Under the what-if: each row's prediction beside the plain one, and each line space's ratio over
/// its N-tree and the N-tree's perfect-skip bound, plain and under the what-if.
void print_what_if(const std::vector<Explained>& rows, const std::string& what_if) {
    fmt::print("\nwhat if {}: ns per ray (the measured time scaled as the model's prediction scales)\n", what_if);
    fmt::print("{:<12} {:<26} {:<9} {:>9} {:>9} {:>9} {:>9} {:>9}\n", "scene", "structure", "batch", "ns/ray",
               "model", "what-if", "skip max", "what-if");
    std::map<std::string, const Explained*> trees;
    for (const Explained& e : rows) {
        const std::string spec = e.row.at("structure") + (e.row.at("params").empty() ? "" : ":" + e.row.at("params"));
        fmt::print("{:<12} {:<26} {:<9} {:>9.1f} {:>9.1f} {:>9.1f} {:>9} {:>9}\n", e.row.at("scene"), spec,
                   batch_label(e.row), e.measured, e.predicted, e.what_if_time(), bound_text(e.measured, e.skip_bound),
                   bound_text(e.what_if_time(), e.what_if_skip));
        if (e.row.at("structure") == "ntree") trees[key_of(e.row, e.row.at("params"))] = &e;
    }
    fmt::print("\n{:<12} {:<30} {:<9} {:>10} {:>10} {:>10} {:>10}\n", "scene", "line space", "batch", "predicted",
               "what-if", "perfect", "what-if");
    for (const Explained& e : rows) {
        const auto t = e.row.at("structure") == "linespace" ? trees.find(key_of(e.row, tree_params(e.row.at("params"))))
                                                            : trees.end();
        if (t == trees.end()) continue;
        const Explained& tree = *t->second;
        fmt::print("{:<12} {:<30} {:<9} {:>10.3f} {:>10.3f} {:>10} {:>10}\n", e.row.at("scene"), e.row.at("params"),
                   batch_label(e.row), tree.predicted / e.predicted, tree.what_if / e.what_if,
                   bound_text(tree.measured, tree.skip_bound), bound_text(tree.what_if_time(), tree.what_if_skip));
    }
}

void write_csv(const std::string& path, const std::vector<Explained>& rows, const Calibration& cal,
               const std::string& what_if) {
    std::vector<std::string> header = {"scene", "structure", "params", "batch", "view", "rays", "measured_ns", "predicted_ns"};
    for (const char* p : kPartNames) header.push_back(std::string("ns_") + p);
    for (const char* c : {"skip_bound_ns", "rest_bound_ns", "git_sha", "calibration_git_sha", "cpu", "calibration_cpu", "cache"})
        header.push_back(c);
    if (!what_if.empty())  // the what-if's columns only when asked: explain.csv files keep their header
        for (const char* c : {"what_if", "what_if_predicted_ns", "what_if_time_ns", "what_if_skip_bound_ns"})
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
        if (!what_if.empty()) {
            f.push_back(csv_quote(what_if));
            f.push_back(fmt::format("{:.6g}", e.what_if));
            f.push_back(fmt::format("{:.6g}", e.what_if_time()));
            f.push_back(e.what_if_skip ? fmt::format("{:.6g}", *e.what_if_skip) : "");
        }
        out.append(f);
    }
}

}  // namespace

int run_explain(const ExplainOptions& o) {
    const Calibration cal = read_calibration(o.calibration);
    const Calibration what_if = scaled(cal, parse_what_if(o.what_if));
    std::vector<Explained> rows;
    for (const CsvRecord& r : read_records(o.results)) {
        for (const char* c : {"scene", "structure", "params", "batch", "view", "rays", "threads", "status", "git_sha",
                              "cpu", "timing_group"})
            if (!r.count(c)) throw InputError("'" + o.results + "' has no column '" + c + "': not a comparison CSV of this lsbench");
        if (auto e = explain_row(r, cal, what_if)) rows.push_back(std::move(*e));
    }
    if (rows.empty())
        throw InputError("'" + o.results + "' has no 1-thread row with the walk's counters and a time to explain");
    fmt::print("explain {}: {} rows, unit costs of {} (calibrated at {} on {})\n", o.results, rows.size(), o.calibration,
               cal.git_sha, cal.cpu);
    print_rows(rows);
    print_ratios(rows);
    if (!o.what_if.empty()) print_what_if(rows, o.what_if);
    if (!o.csv.empty()) write_csv(o.csv, rows, cal, o.what_if);
    return 0;
}

}  // namespace lsb
