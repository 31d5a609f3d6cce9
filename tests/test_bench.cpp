// lsbench bench: one row per structure and batch, with the contract's columns; counters
// only where the structure fills them (empty, not zero, elsewhere); no verification columns.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "core/error.h"
#include "harness/commands/commands.h"
#include "harness/result_rows.h"
#include "harness/results_csv.h"
#include "tests/support/results_rows.h"
#include "tests/support/temp_files.h"

namespace {

namespace fs = std::filesystem;

using lsb::testing::CsvRow;
using lsb::testing::read_rows;

class BenchCommand : public ::testing::Test {
protected:
    void SetUp() override {
        lsb::RecordOptions r;
        r.scene = kScene;
        r.out = (dir_ / "rays").string();
        r.resolution = 16;
        r.bounces = 1;
        ASSERT_EQ(lsb::run_record(r), 0);
    }
    lsb::BenchOptions options() const {
        lsb::BenchOptions o;
        o.scene = kScene;
        o.rays = (dir_ / "rays").string();
        o.csv = (dir_ / "bench.csv").string();
        o.repetitions = 2;
        o.min_time_s = 0.01;
        return o;
    }

    static constexpr const char* kScene = "sphereflake:1";
    lsb::testing::TempDir dir_{"lsb_test_bench"};
};

TEST_F(BenchCommand, WritesOneRowPerStructureAndBatchWithTheContractsColumns) {
    lsb::BenchOptions o = options();
    o.accels = {"embree", "bruteforce"};
    o.json = (dir_ / "bench.json").string();
    ASSERT_EQ(lsb::run_bench(o), 0);

    const std::vector<CsvRow> rows = read_rows(o.csv);
    ASSERT_EQ(rows.size(), 2u * 3u);  // primary, bounce1, shadow
    const std::vector<std::string> batches = {"primary", "bounce1", "shadow"};
    for (std::size_t i = 0; i < rows.size(); ++i) {
        const CsvRow& r = rows[i];
        EXPECT_EQ(r.at("scene"), kScene);
        EXPECT_EQ(r.at("structure"), i < 3 ? "embree" : "bruteforce");
        EXPECT_EQ(r.at("batch"), batches[i % 3]);
        EXPECT_EQ(r.at("threads"), std::to_string(lsb::resolve_threads(0)));
        EXPECT_EQ(r.at("status"), "ok");
        EXPECT_EQ(r.at("repetitions"), "2");
        EXPECT_FALSE(r.at("mrays_per_s").empty());  // measured (its size is not tested)
        EXPECT_FALSE(r.at("mrays_per_s_stddev").empty());
        EXPECT_FALSE(r.at("build_s").empty());
        EXPECT_FALSE(r.at("memory_bytes").empty());
        EXPECT_GT(std::stod(r.at("peak_rss_bytes")), 0.0);
        EXPECT_TRUE(r.at("mismatches").empty()) << "bench does not verify";
        EXPECT_TRUE(r.at("ties").empty());
        EXPECT_TRUE(r.at("ls_lookups_per_ray").empty()) << "neither structure has a line space";
        EXPECT_TRUE(r.at("node_visits_per_ray").empty()) << "neither structure counts nodes";
        if (r.at("structure") == "embree") {
            EXPECT_TRUE(r.at("prim_tests_per_ray").empty()) << "Embree counts nothing";
        } else {
            // Brute force tests every primitive on every closest-hit ray.
            ASSERT_FALSE(r.at("prim_tests_per_ray").empty());
            if (r.at("batch") != "shadow") {
                EXPECT_EQ(std::stod(r.at("prim_tests_per_ray")), std::stod(r.at("prims")));
            }
        }
    }

    // Google Benchmark's JSON lists every benchmark by our name.
    const std::string text = lsb::testing::read_file(o.json);
    EXPECT_NE(text.find("\"benchmarks\""), std::string::npos);
    EXPECT_NE(text.find("sphereflake:1/bruteforce/bounce1"), std::string::npos);
    EXPECT_EQ(text.find_last_not_of(" \n"), text.rfind('}'));  // closed once, after the last run
}

TEST_F(BenchCommand, ColdRowsTimeOneThreadAndCountMissesOnEmptiedCaches) {
    lsb::BenchOptions o = options();
    o.accels = {"ntree:N=4,d=2"};
    o.threads = 2;
    o.cold = true;
    EXPECT_THROW(lsb::run_bench(o), lsb::InputError) << "a cold trace flushes and times on one thread";
    EXPECT_FALSE(fs::exists(o.csv));
    o.threads = 1;
    o.repetitions = 1;
    ASSERT_EQ(lsb::run_bench(o), 0);
    o.cold = false;
    ASSERT_EQ(lsb::run_bench(o), 0);
    const std::vector<CsvRow> rows = read_rows(o.csv);
    ASSERT_EQ(rows.size(), 2u * 3u);
    for (std::size_t i = 0; i < 3; ++i) {
        const CsvRow& cold = rows[i];
        const CsvRow& warm = rows[i + 3];
        EXPECT_EQ(cold.at("cache"), "cold");
        EXPECT_EQ(warm.at("cache"), "warm");
        EXPECT_GT(std::stod(cold.at("mrays_per_s")), 0.0);
        EXPECT_EQ(cold.at("exact_tests_per_ray"), warm.at("exact_tests_per_ray")) << "the same walks";
        // The whole structure fits the simulated 16 MiB cache: warm misses nothing there.
        EXPECT_EQ(std::stod(warm.at("misses_16m_per_ray")), 0.0) << warm.at("batch");
        EXPECT_GT(std::stod(cold.at("misses_16m_per_ray")), 0.0) << cold.at("batch");
    }
}

TEST_F(BenchCommand, VerifiedRowsCountWhatBenchRowsCount) {
    // verify's trace is the counting pass's warm-up, so its misses are those of the steady
    // state: none of 16 MiB, for a structure this small, on the first batch as on the others. (The two
    // builds may land differently modulo 64 bytes, so lines are not compared.)
    lsb::BenchOptions o = options();
    o.accels = {"ntree:N=4,d=2"};
    o.threads = 1;
    o.repetitions = 1;
    ASSERT_EQ(lsb::run_bench(o), 0);
    lsb::VerifyOptions v;
    v.scene = kScene;
    v.rays = o.rays;
    v.accels = o.accels;
    v.threads = 1;
    v.csv = (dir_ / "verify.csv").string();
    ASSERT_EQ(lsb::run_verify(v), 0);
    const std::vector<CsvRow> bench = read_rows(o.csv), verified = read_rows(v.csv);
    ASSERT_EQ(bench.size(), verified.size());
    for (std::size_t i = 0; i < bench.size(); ++i)
        EXPECT_EQ(bench[i].at("exact_tests_per_ray"), verified[i].at("exact_tests_per_ray"));
    for (std::size_t i = 0; i < bench.size(); ++i)
        EXPECT_EQ(std::stod(verified[i].at("misses_16m_per_ray")), 0.0) << verified[i].at("batch");
}

TEST_F(BenchCommand, BadStructureIsRefusedBeforeAnyWork) {
    lsb::BenchOptions o = options();
    o.accels = {"embree", "linespace:N=99"};
    EXPECT_THROW(lsb::run_bench(o), lsb::InputError);
    EXPECT_FALSE(fs::exists(o.csv)) << "no row (not even a header) before the arguments are checked";
    o.accels = {"embree"};
    o.repetitions = 0;
    EXPECT_THROW(lsb::run_bench(o), lsb::InputError);
}

TEST_F(BenchCommand, StructureAboveTheMemoryBudgetIsRefused) {
    lsb::BenchOptions o = options();
    o.accels = {"embree"};
    o.memory_budget_bytes = 1;  // Embree's BVH takes more than a byte
    EXPECT_THROW(lsb::run_bench(o), lsb::InputError);
}

TEST_F(BenchCommand, BatchesWithoutRaysBetweenOthersAreListedAndNotTimed) {
    // A mirror floor under an empty sky: primary rays hit it, bounce1 leaves into nothing, so
    // bounce2 and bounce3 are empty while shadow (after them in the batch order) is not.
    const fs::path scene = dir_ / "floor.obj";
    std::ofstream(scene) << "v -4 0 -4\nv 4 0 -4\nv 4 0 4\nv -4 0 4\nf 1 3 2\nf 1 4 3\n";
    lsb::RecordOptions r;
    r.scene = scene.string();
    r.out = (dir_ / "floor_rays").string();
    r.resolution = 16;
    r.bounces = 3;
    ASSERT_EQ(lsb::run_record(r), 0);
    lsb::BenchOptions o = options();
    o.scene = scene.string();
    o.rays = r.out;
    o.accels = {"bruteforce", "embree"};
    ASSERT_EQ(lsb::run_bench(o), 0);
    const std::vector<CsvRow> rows = read_rows(o.csv);
    ASSERT_EQ(rows.size(), 2u * 5u);  // primary, bounce1..3, shadow
    for (const CsvRow& row : rows) {
        const bool empty = row.at("rays") == "0";
        EXPECT_EQ(empty, row.at("batch") == "bounce2" || row.at("batch") == "bounce3") << row.at("batch");
        EXPECT_EQ(row.at("mrays_per_s").empty(), empty) << row.at("structure") << " " << row.at("batch");
    }
}

TEST(BenchCore, CountersAreEmptyWhereTheStructureDoesNotFillThem) {
    lsb::ResultRow row;
    lsb::TraceCounters c;
    c.node_visits = 30;
    c.prim_tests = 10;
    lsb::set_counters(row, {true, false, false}, c, 10);
    ASSERT_TRUE(row.node_visits_per_ray);
    EXPECT_EQ(*row.node_visits_per_ray, 3.0);
    EXPECT_FALSE(row.prim_tests_per_ray);
    EXPECT_FALSE(row.ls_lookups_per_ray);
    EXPECT_FALSE(row.ls_skips_per_ray);
}

}  // namespace
