// The cost model (harness/cost_model.h): the fit recovers known unit costs and never goes
// negative, the calibration file round-trips and refuses what it cannot read, and `lsbench
// explain` prices a bench CSV's rows as counts x unit costs, summed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "core/error.h"
#include "harness/calibration_workloads.h"
#include "harness/commands/commands.h"
#include "harness/cost_model.h"
#include "harness/registry.h"
#include "harness/trace.h"
#include "harness/results_csv.h"
#include "rays/batch_file.h"
#include "tests/support/lsbench_process.h"
#include "tests/support/results_rows.h"
#include "tests/support/temp_files.h"

namespace lsb {
namespace {

using lsb::testing::CsvRow;
using lsb::testing::read_rows;

PartCounts known_costs() { return {20, 3, 2, 40, 10, 8, 12, 10, 30, 25, 60, 2, 12, 90}; }

std::vector<PartCounts> random_counts(int rows) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(0.0, 50.0);
    std::vector<PartCounts> out;
    for (int i = 0; i < rows; ++i) {
        PartCounts c{};
        c[0] = 1.0;
        for (int p = 1; p < kParts; ++p) c[p] = u(rng) * (i % kParts == p ? 4.0 : 1.0);
        out.push_back(c);
    }
    return out;
}

TEST(CostModel, TheFitRecoversUnitCostsFromExactTimes) {
    const std::vector<PartCounts> counts = random_counts(40);
    Calibration truth;
    truth.ns = known_costs();
    std::vector<double> ns;
    for (const PartCounts& c : counts) ns.push_back(predicted_ns(truth, c));
    const PartCounts fit = fit_unit_costs(counts, ns);
    for (int p = 0; p < kParts; ++p) EXPECT_NEAR(fit[p], truth.ns[p], 1e-3 * truth.ns[p]) << kPartNames[p];
}

TEST(CostModel, TheFitNeverGivesANegativeCost) {
    // Times that fall as cells rise: the unconstrained fit would price a cell below zero.
    std::vector<PartCounts> counts;
    std::vector<double> ns;
    for (int i = 0; i < 12; ++i) {
        PartCounts c{};
        c[0] = 1.0, c[1] = double(i), c[5] = double(12 - i);
        counts.push_back(c);
        ns.push_back(100.0 + 10.0 * double(12 - i) - 2.0 * double(i));
    }
    const PartCounts fit = fit_unit_costs(counts, ns);
    for (int p = 0; p < kParts; ++p) EXPECT_GE(fit[p], 0.0) << kPartNames[p];
}

TEST(CostModel, PredictionIsTheSumOfCountsTimesUnitCosts) {
    Calibration cal;
    cal.ns = known_costs();
    PartCounts c{};
    c[0] = 1, c[1] = 10, c[13] = 2;
    EXPECT_DOUBLE_EQ(predicted_ns(cal, c), 20 + 30 + 180);
    EXPECT_DOUBLE_EQ(predicted_terms(cal, c)[1], 30);
}

TEST(CostModel, PartsOfACsvRowAreThoseOfItsCounters) {
    TraceCounters t;
    t.node_visits = 40, t.leaf_visits = 8, t.blocks = 12, t.sphere_blocks = 2, t.exact_tests = 6;
    t.sphere_exact_tests = 1, t.ls_lookups = 4, t.misses_32k = 16, t.misses_512k = 10, t.misses_16m = 3;
    t.node_entries[0] = 2, t.node_entries[1] = 6;
    ResultRow row;
    row.node_visits_per_ray = 20, row.leaf_visits_per_ray = 4, row.blocks_per_ray = 6, row.sphere_blocks_per_ray = 1;
    row.exact_tests_per_ray = 3, row.sphere_exact_tests_per_ray = 0.5, row.ls_lookups_per_ray = 2;
    row.misses_32k_per_ray = 8, row.misses_512k_per_ray = 5, row.misses_16m_per_ray = 1.5, row.node_entries_per_ray = {1, 3};
    const std::vector<std::string> fields = split_csv_line(csv_line(row));
    CsvRecord record;
    for (std::size_t i = 0; i < fields.size(); ++i) record[result_columns()[i]] = fields[i];
    record["coherence"] = "0.25";
    const std::optional<PartCounts> from_row = part_counts(record);
    ASSERT_TRUE(from_row);
    const PartCounts from_counters = part_counts(t, 2.0, 0.25);
    for (int p = 0; p < kParts; ++p) EXPECT_DOUBLE_EQ((*from_row)[p], from_counters[p]) << kPartNames[p];
    record["exact_tests_per_ray"] = "";
    EXPECT_FALSE(part_counts(record)) << "a row without a counter the model needs is not priced";
}

TEST(CostModel, TheCalibrationFileRoundTripsAndRefusesWhatItCannotRead) {
    lsb::testing::TempDir dir("lsb_test_cost_model");
    const std::string path = (dir / "cal.csv").string();
    Calibration cal;
    cal.ns = known_costs();
    cal.git_sha = "abc123", cal.cpu = "A CPU, with a comma", cal.date = "2026-12-17T00:00:00Z";
    write_calibration(path, cal);
    const Calibration back = read_calibration(path);
    for (int p = 0; p < kParts; ++p) EXPECT_DOUBLE_EQ(back.ns[p], cal.ns[p]);
    EXPECT_EQ(back.git_sha, cal.git_sha);
    EXPECT_EQ(back.cpu, cal.cpu);
    EXPECT_THROW(read_calibration((dir / "none.csv").string()), InputError);
    auto write = [&](const std::string& text) {
        std::ofstream(path) << text;
        return path;
    };
    EXPECT_THROW(read_calibration(write("scene,prims\n")), InputError) << "another CSV";
    EXPECT_THROW(read_calibration(write("part,ns,meaning\nray,1,x\n")), InputError) << "parts missing";
    std::string all = "part,ns,meaning\n";
    for (const char* p : kPartNames) all += std::string(p) + ",1,x\n";
    EXPECT_NO_THROW(read_calibration(write(all)));
    EXPECT_THROW(read_calibration(write(all + "cell,-1,x\n")), InputError) << "a negative cost";
    EXPECT_THROW(read_calibration(write(all + "cell,fast,x\n")), InputError);
    EXPECT_THROW(read_calibration(write(all + "warp,1,x\n")), InputError) << "an unknown part";
}

/// A small sphereflake's batches recorded into `dir` and benched on one thread, one short round,
/// into dir/bench.csv: what explain prices. Returns the bench options (their csv, for more rows).
BenchOptions bench_sphereflake(const lsb::testing::TempDir& dir, std::vector<std::string> accels) {
    RecordOptions r;
    r.scene = "sphereflake:1", r.out = (dir / "rays").string(), r.resolution = 16, r.bounces = 1;
    EXPECT_EQ(run_record(r), 0);
    BenchOptions b;
    b.scene = r.scene, b.rays = r.out, b.csv = (dir / "bench.csv").string(), b.threads = 1;
    b.repetitions = 1, b.min_time_s = 0.01, b.accels = std::move(accels);
    EXPECT_EQ(run_bench(b), 0);
    return b;
}

TEST(ExplainCommand, PricesEveryOneThreadRowAsCountsTimesUnitCosts) {
    lsb::testing::TempDir dir("lsb_test_explain");
    BenchOptions b = bench_sphereflake(dir, {"ntree:N=4,d=2", "linespace:N=4,d=2", "embree"});
    Calibration cal;
    cal.ns = known_costs();
    write_calibration((dir / "cal.csv").string(), cal);
    ExplainOptions e{b.csv, (dir / "cal.csv").string(), (dir / "explain.csv").string()};
    ASSERT_EQ(run_explain(e), 0);
    std::string explain_header;
    std::getline(std::ifstream(e.csv) >> std::ws, explain_header);
    const std::vector<CsvRow> bench = read_rows(b.csv), explained = read_rows(e.csv, explain_header);
    ASSERT_EQ(explained.size(), 6u) << "the N-tree's and the line space's rows; Embree has no walk counters";
    for (std::size_t i = 0; i < explained.size(); ++i) {
        const CsvRow& x = explained[i];
        const CsvRow& row = bench[i];
        CsvRecord record(row.begin(), row.end());
        const double expected = predicted_ns(cal, *part_counts(record));
        EXPECT_NEAR(std::stod(x.at("predicted_ns")), expected, 1e-4 * expected);
        double sum = 0;
        for (const char* p : kPartNames) sum += std::stod(x.at(std::string("ns_") + p));
        EXPECT_NEAR(sum, expected, 1e-4 * expected);
        const double measured = 1000.0 / std::stod(row.at("mrays_per_s_median"));  // 6 significant digits each way
        EXPECT_NEAR(std::stod(x.at("measured_ns")), measured, 1e-5 * measured);
        EXPECT_FALSE(x.at("skip_bound_ns").empty());
        EXPECT_EQ(x.at("cache"), "warm");
    }
    // Cold rows of the same structures are rows of their own, priced with their cold misses.
    b.cold = true, b.accels = {"ntree:N=4,d=2"};
    ASSERT_EQ(run_bench(b), 0);
    const std::string cold_csv = (dir / "explain-cold.csv").string();
    ASSERT_EQ(run_explain({b.csv, e.calibration, cold_csv}), 0);
    const std::vector<CsvRow> with_cold = read_rows(cold_csv, explain_header);
    ASSERT_EQ(with_cold.size(), 9u);
    for (std::size_t i = 6; i < 9; ++i) {
        EXPECT_EQ(with_cold[i].at("cache"), "cold");
        EXPECT_GT(std::stod(with_cold[i].at("ns_miss_16m")), std::stod(with_cold[i - 6].at("ns_miss_16m")));
    }
    EXPECT_THROW(run_explain({(dir / "cal.csv").string(), e.calibration, ""}), InputError) << "not a comparison CSV";
    const lsb::testing::CliResult missing = lsb::testing::lsbench("explain --results " + b.csv + " --calibration /nonexistent");
    EXPECT_EQ(missing.status, 2);
    EXPECT_NE(missing.err.find("calibration"), std::string::npos) << missing.err;
}

TEST(CostModel, AWhatIfScalesTheNamedPartsOnly) {
    const PartCounts ones = parse_what_if("");
    for (double f : ones) EXPECT_EQ(f, 1.0);
    const PartCounts f = parse_what_if("leaf=0.5,block=0.25,exact=0");
    Calibration cal;
    cal.ns = known_costs();
    const Calibration s = scaled(cal, f);
    for (int p = 0; p < kParts; ++p) {
        const double want = p == int(Part::leaf) ? 0.5 : p == int(Part::block) ? 0.25 : p == int(Part::exact) ? 0 : 1;
        EXPECT_EQ(s.ns[p], cal.ns[p] * want) << kPartNames[p];
    }
    const PartCounts counts = random_counts(1)[0];
    EXPECT_EQ(predicted_ns(scaled(cal, ones), counts), predicted_ns(cal, counts));
    for (const char* bad : {"leaves=0.5", "leaf", "leaf=-1", "leaf=x", "leaf=0.5,leaf=0.5", "leaf=inf", "leaf=0.5x"})
        EXPECT_THROW(parse_what_if(bad), InputError) << bad;
}

/// The explain CSV's rows of `results` with `what_if` (and the plain columns).
std::vector<CsvRow> explained_with(const std::string& results, const std::string& calibration, const std::string& csv,
                                   const std::string& what_if) {
    ExplainOptions e{results, calibration, csv, what_if};
    EXPECT_EQ(run_explain(e), 0);
    std::string header;
    std::getline(std::ifstream(csv) >> std::ws, header);
    return read_rows(csv, header);
}

TEST(ExplainCommand, AWhatIfOfOneIsThePlainPredictionAndAnUnusedPartChangesNothing) {
    lsb::testing::TempDir dir("lsb_test_what_if");
    const BenchOptions b = bench_sphereflake(dir, {"ntree:N=4,d=2", "linespace:N=4,d=2"});
    Calibration cal;
    cal.ns = known_costs();
    const std::string cal_path = (dir / "cal.csv").string();
    write_calibration(cal_path, cal);
    // A part these rows never use (its term is 0 in every row), scaled, changes nothing either.
    const std::vector<CsvRow> plain = explained_with(b.csv, cal_path, (dir / "plain.csv").string(), "cell=1");
    std::string unused;
    for (const char* p : kPartNames)
        if (unused.empty() && std::all_of(plain.begin(), plain.end(), [&](const CsvRow& x) {
                return std::stod(x.at(std::string("ns_") + p)) == 0.0;
            }))
            unused = p;
    ASSERT_FALSE(unused.empty()) << "every part is used by these rows";
    for (const std::string& what_if : {std::string("cell=1,leaf=1"), unused + "=0.5"}) {
        const std::vector<CsvRow> rows = explained_with(b.csv, cal_path, (dir / (what_if + ".csv")).string(), what_if);
        ASSERT_EQ(rows.size(), 6u);
        for (const CsvRow& x : rows) {
            EXPECT_EQ(x.at("what_if"), what_if);
            EXPECT_EQ(x.at("what_if_predicted_ns"), x.at("predicted_ns")) << what_if;
            EXPECT_NEAR(std::stod(x.at("what_if_time_ns")), std::stod(x.at("measured_ns")), 1e-5 * std::stod(x.at("measured_ns")));
            EXPECT_EQ(x.at("what_if_skip_bound_ns"), x.at("skip_bound_ns")) << what_if;
        }
    }
    // Leaves twice as cheap: every row's prediction falls by half its leaf terms, and the walk's
    // share, so the perfect skip's bound, rises.
    const std::vector<CsvRow> rows = explained_with(b.csv, cal_path, (dir / "half.csv").string(),
                                                    "leaf=0.5,sphere_block=0.5,sphere_exact=0.5");
    for (const CsvRow& x : rows) {
        const double leaves = std::stod(x.at("ns_leaf")) + std::stod(x.at("ns_sphere_block")) + std::stod(x.at("ns_sphere_exact"));
        EXPECT_NEAR(std::stod(x.at("what_if_predicted_ns")), std::stod(x.at("predicted_ns")) - leaves / 2,
                    1e-4 * std::stod(x.at("predicted_ns")));
        const double t = std::stod(x.at("measured_ns")), tw = std::stod(x.at("what_if_time_ns"));
        EXPECT_GE(tw / (tw - std::stod(x.at("what_if_skip_bound_ns"))), t / (t - std::stod(x.at("skip_bound_ns"))));
    }
    const lsb::testing::CliResult bad =
        lsb::testing::lsbench("explain --results " + b.csv + " --calibration " + cal_path + " --what-if leaves=0.5");
    EXPECT_EQ(bad.status, 2);
    EXPECT_NE(bad.err.find("not PART=FACTOR"), std::string::npos) << bad.err;
}

/// The counts per ray of a calibration workload.
PartCounts counts_of(const std::vector<Scene>& scenes, const CalibrationWorkload& w) {
    auto accel = make_accel(parse_accel_spec(w.accel));
    accel->build(scenes[std::size_t(w.scene)], {});
    return part_counts(count_trace(*accel, w.rays, w.any_hit ? BatchKind::shadow : BatchKind::primary, 1),
                       double(w.rays.size()), batch_coherence(w.rays));
}

TEST(CalibrationWorkloads, EachIsolatesThePartsItIsNamedFor) {
    const std::vector<Scene> scenes = calibration_scenes();
    std::map<std::string, PartCounts> c;
    for (const CalibrationWorkload& w : calibration_workloads())
        if (w.scene < 11) c[w.name] = counts_of(scenes, w);  // the two big trees are left to calibrate itself
    const auto part = [](Part p) { return std::size_t(p); };
    double cells = 0;
    for (const char* n : {"empty cells N=4", "empty cells N=8", "empty cells N=12", "empty cells N=16"}) {
        EXPECT_GT(c.at(n)[part(Part::cell)], cells + 5) << n << ": more cells per ray as N grows";
        EXPECT_LT(c.at(n)[part(Part::leaf)], 0.1) << n << ": almost no leaf";
        cells = c.at(n)[part(Part::cell)];
    }
    EXPECT_GT(c.at("root lookup N=16")[part(Part::lookup)], 0.9);
    EXPECT_LT(c.at("root lookup N=16")[part(Part::cell)], 3.0) << "the lookup skips the walk";
    EXPECT_GT(c.at("node walks N=2 d=6")[part(Part::walk)], 20.0);
    EXPECT_NEAR(c.at("8 triangles hit")[part(Part::exact)], 8.0, 0.1);
    EXPECT_NEAR(c.at("32 triangles hit")[part(Part::exact)], 32.0, 0.5);
    EXPECT_NEAR(c.at("8 spheres hit")[part(Part::sphere_exact)], 8.0, 0.1);
    EXPECT_NEAR(c.at("32 spheres hit")[part(Part::sphere_exact)], 32.0, 0.5);
    EXPECT_GT(c.at("leaves of 24 triangles")[part(Part::block)], 2.5 * c.at("leaves of 24 triangles")[part(Part::leaf)]);
    EXPECT_LT(c.at("leaves of 24 triangles")[part(Part::exact)], 1.0) << "the pre-test rejects almost every lane";
    EXPECT_GT(c.at("leaves of 16 spheres")[part(Part::sphere_block)], 1.5 * c.at("leaves of 16 spheres")[part(Part::leaf)]);
    const PartCounts& in_order = c.at("camera rays in order, 300 KiB tree");
    const PartCounts& shuffled = c.at("camera rays shuffled, 300 KiB tree");
    for (Part p : {Part::cell, Part::walk, Part::leaf, Part::block, Part::exact})
        EXPECT_DOUBLE_EQ(in_order[part(p)], shuffled[part(p)]) << kPartNames[part(p)] << ": the same walks";
    EXPECT_GT(shuffled[part(Part::miss_32k)], in_order[part(Part::miss_32k)] + 3.0) << "only the caches differ";
}

TEST(CalibrateCommand, RefusesBadArgumentsBeforeAnyWork) {
    EXPECT_EQ(lsb::testing::lsbench("calibrate").status, 2) << "--out is required";
    const lsb::testing::CliResult r = lsb::testing::lsbench("calibrate --out /tmp/x.csv --repetitions 0");
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("repetitions"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace lsb
