#include "harness/cost_model.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "harness/results_csv.h"

namespace lsb {

PartCounts part_counts(const TraceCounters& c, double rays, double coherence) {
    double walks = 0;
    for (std::uint64_t e : c.node_entries) walks += double(e);
    const double incoherence = 1.0 - std::clamp(coherence, 0.0, 1.0);
    const PartCounts total = {rays,
                              double(c.node_visits),
                              double(c.node_visits) * incoherence,
                              walks,
                              walks * incoherence,
                              double(c.leaf_visits),
                              double(c.blocks - c.sphere_blocks),
                              double(c.sphere_blocks),
                              double(c.exact_tests - c.sphere_exact_tests),
                              double(c.sphere_exact_tests),
                              double(c.ls_lookups),
                              double(c.misses_32k - c.misses_512k),
                              double(c.misses_512k - c.misses_16m),
                              double(c.misses_16m)};
    PartCounts per_ray{};
    for (int p = 0; p < kParts; ++p) per_ray[p] = rays > 0 ? total[p] / rays : 0.0;
    return per_ray;
}

namespace {

std::optional<double> number(const CsvRecord& row, const std::string& column) {
    const auto it = row.find(column);
    if (it == row.end() || it->second.empty()) return std::nullopt;
    char* end = nullptr;
    const double v = std::strtod(it->second.c_str(), &end);
    if (end == it->second.c_str() || *end != '\0' || !std::isfinite(v)) return std::nullopt;
    return v;
}

}  // namespace

std::optional<PartCounts> part_counts(const CsvRecord& row) {
    const char* const columns[] = {"node_visits_per_ray", "leaf_visits_per_ray", "blocks_per_ray",
                                   "sphere_blocks_per_ray", "exact_tests_per_ray", "sphere_exact_tests_per_ray",
                                   "misses_32k_per_ray", "misses_512k_per_ray", "misses_16m_per_ray"};
    double v[9];
    for (int i = 0; i < 9; ++i) {
        const std::optional<double> x = number(row, columns[i]);
        if (!x) return std::nullopt;
        v[i] = *x;
    }
    // The octree's node_visits are the non-empty nodes entered; the empty leaves it steps over
    // cost a step too (HARNESS.md, "Counters").
    const auto structure = row.find("structure");
    if (structure != row.end() && structure->second == "octree") v[0] += number(row, "empty_cells_per_ray").value_or(0.0);
    const auto entries = row.find("node_entries_per_ray");
    if (entries == row.end() || entries->second.empty()) return std::nullopt;
    double walks = 0;
    std::stringstream in(entries->second);
    for (std::string depth; std::getline(in, depth, ';');) walks += std::strtod(depth.c_str(), nullptr);
    const std::optional<double> coherence = number(row, "coherence");
    if (!coherence) return std::nullopt;
    const double incoherence = 1.0 - std::clamp(*coherence, 0.0, 1.0);
    return PartCounts{1.0,         v[0],        v[0] * incoherence, walks, walks * incoherence, v[1], v[2] - v[3], v[3],
                      v[4] - v[5], v[5],        number(row, "ls_lookups_per_ray").value_or(0.0), v[6] - v[7],
                      v[7] - v[8], v[8]};
}

PartCounts predicted_terms(const Calibration& cal, const PartCounts& counts) {
    PartCounts terms{};
    for (int p = 0; p < kParts; ++p) terms[p] = cal.ns[p] * counts[p];
    return terms;
}

double predicted_ns(const Calibration& cal, const PartCounts& counts) {
    double sum = 0;
    for (double t : predicted_terms(cal, counts)) sum += t;
    return sum;
}

PartCounts parse_what_if(const std::string& text) {
    PartCounts factors;
    factors.fill(1.0);
    std::array<bool, kParts> named{};
    std::stringstream in(text);
    for (std::string item; std::getline(in, item, ',');) {
        const std::size_t eq = item.find('=');
        const std::string part = item.substr(0, eq);
        const auto* at = std::find_if(std::begin(kPartNames), std::end(kPartNames),
                                      [&](const char* n) { return part == n; });
        if (eq == std::string::npos || at == std::end(kPartNames))
            throw InputError("--what-if: '" + item + "' is not PART=FACTOR with a part of the cost model (" +
                             fmt::format("{}", fmt::join(kPartNames, ", ")) + ")");
        const int p = int(at - std::begin(kPartNames));
        char* end = nullptr;
        const double f = std::strtod(item.c_str() + eq + 1, &end);
        if (end == item.c_str() + eq + 1 || *end != '\0' || !std::isfinite(f) || f < 0)
            throw InputError("--what-if: the factor of '" + part + "' must be a finite number >= 0, not '" +
                             item.substr(eq + 1) + "'");
        if (named[p]) throw InputError("--what-if: '" + part + "' is named twice");
        named[p] = true;
        factors[p] = f;
    }
    return factors;
}

Calibration scaled(const Calibration& cal, const PartCounts& factors) {
    Calibration out = cal;
    for (int p = 0; p < kParts; ++p) out.ns[p] *= factors[p];
    return out;
}

PartCounts fit_unit_costs(const std::vector<PartCounts>& counts, const std::vector<double>& ns) {
    // Rows scaled by 1 / ns: minimise |A x - 1|^2 over x >= 0, by cyclic coordinate descent on
    // the normal equations G x = h (G = A^T A, h = A^T 1), which converges for this convex problem.
    double g[kParts][kParts] = {}, h[kParts] = {};
    for (std::size_t i = 0; i < counts.size(); ++i)
        for (int p = 0; p < kParts; ++p) {
            const double a = counts[i][p] / ns[i];
            h[p] += a;
            for (int q = 0; q < kParts; ++q) g[p][q] += a * counts[i][q] / ns[i];
        }
    PartCounts x{};
    for (int sweep = 0; sweep < 20000; ++sweep)
        for (int p = 0; p < kParts; ++p) {
            if (g[p][p] <= 0) continue;  // a part no workload has: left at 0
            double r = h[p];
            for (int q = 0; q < kParts; ++q) r -= q == p ? 0.0 : g[p][q] * x[q];
            x[p] = std::max(0.0, r / g[p][p]);
        }
    return x;
}

void write_calibration(const std::string& path, const Calibration& cal) {
    std::ofstream out(path);
    if (!out) throw InputError("cannot write the calibration file '" + path + "'");
    out << "# lsbench calibrate: unit costs of the walk's parts (HARNESS.md, \"Cost model\")\n";
    out << "# git_sha=" << cal.git_sha << "\n# cpu=" << cal.cpu << "\n# date=" << cal.date << "\n# threads=" << cal.threads
        << "\n";
    out << "part,ns,meaning\n";
    for (int p = 0; p < kParts; ++p)
        out << kPartNames[p] << ',' << fmt::format("{:.6g}", cal.ns[p]) << ',' << csv_quote(kPartMeanings[p]) << '\n';
    if (!out.flush()) throw InputError("cannot write the calibration file '" + path + "'");
}

Calibration read_calibration(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw InputError("cannot read the calibration file '" + path + "' (made by 'lsbench calibrate')");
    Calibration cal;
    bool seen[kParts] = {};
    bool header = false;
    for (std::string line; std::getline(in, line);) {
        if (line.starts_with("# ")) {
            const auto eq = line.find('=');
            if (eq == std::string::npos) continue;
            const std::string key = line.substr(2, eq - 2), value = line.substr(eq + 1);
            if (key == "git_sha") cal.git_sha = value;
            else if (key == "cpu") cal.cpu = value;
            else if (key == "date") cal.date = value;
            else if (key == "threads") cal.threads = std::atoi(value.c_str());
            continue;
        }
        if (!header) {
            if (line != "part,ns,meaning") throw InputError("'" + path + "' is not a calibration file: its header is '" + line + "'");
            header = true;
            continue;
        }
        const std::vector<std::string> f = split_csv_line(line);
        int p = 0;
        while (p < kParts && f[0] != kPartNames[p]) ++p;
        char* end = nullptr;
        const double ns = f.size() > 1 ? std::strtod(f[1].c_str(), &end) : NAN;
        if (p == kParts || f.size() < 2 || end == f[1].c_str() || *end || !(ns >= 0) || !std::isfinite(ns))
            throw InputError("'" + path + "': bad calibration line '" + line + "'");
        cal.ns[p] = ns;
        seen[p] = true;
    }
    for (int p = 0; p < kParts; ++p)
        if (!seen[p]) throw InputError("'" + path + "' has no unit cost for part '" + kPartNames[p] + "'");
    return cal;
}

}  // namespace lsb
