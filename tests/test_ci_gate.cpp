// The CI gate (scripts/lsb gate) fails on a broken traversal, and says why: wrong line-space
// skips give mismatches against Embree, lost skips make the cost counters regress past the
// baseline. The broken traversal is lsbench_faulty's (tests/support/faulty_lsbench.cpp); the
// baseline and the healthy run are the shipped lsbench's.
#include <gtest/gtest.h>

#include <memory>
#include <regex>
#include <string>

#include "tests/support/lsbench_process.h"
#include "tests/support/temp_files.h"

namespace {

using namespace lsb::testing;

struct CiGate : ::testing::Test {
    static inline std::unique_ptr<TempDir> dir;
    static void SetUpTestSuite() {
        dir = std::make_unique<TempDir>("lsb_gate");
        write_file(*dir / "plan.csv", "scene,accel,batches,res,bounces,view\n"
                                      "sphereflake:3,\"linespace:N=4,d=3,leaf=16\",all,48,2,0\n");
        const CliResult refresh = gate(LSB_LSBENCH, "--refresh-baseline");  // the healthy structure is the baseline
        ASSERT_EQ(refresh.status, 0) << refresh.out << refresh.err;
    }
    static void TearDownTestSuite() { dir.reset(); }

    /// scripts/lsb gate on the one-row plan with `lsbench` (the binary's path), in `environment`;
    /// the sweep goes to a folder of its own in `dir` (a failing gate keeps it).
    static CliResult gate(const std::string& lsbench, const std::string& extra = "", const std::string& environment = "") {
        static int runs = 0;
        const std::string out = (*dir / ("sweep" + std::to_string(runs++))).string();
        return run_command(environment + "python3 " LSB_SOURCE_DIR "/scripts/lsb gate --lsbench " + lsbench +
                           " --plan " + (*dir / "plan.csv").string() + " --baseline " +
                           (*dir / "baseline.csv").string() + " --out " + out + " --repetitions 1 --min-time 0.01 " +
                           extra);
    }
    /// The gate with lsbench_faulty breaking its line spaces by `fault`.
    static CliResult faulty_gate(const std::string& fault) {
        return gate(LSB_LSBENCH_FAULTY, "", fault_environment(fault));
    }
};

/// Whether the gate printed a line matching `pattern` (a regular expression).
bool says(const CliResult& r, const std::string& pattern) { return std::regex_search(r.out, std::regex(pattern)); }

}  // namespace

TEST_F(CiGate, PassesOnTheHealthyTraversal) {
    const CliResult r = gate(LSB_LSBENCH);
    EXPECT_EQ(r.status, 0) << r.out << r.err;
    EXPECT_TRUE(says(r, "\nci-gate: PASS\n")) << r.out;
}

TEST_F(CiGate, FailsWithMismatchesWhenSkipsAreWrong) {
    const CliResult r = faulty_gate("inverted");
    EXPECT_EQ(r.status, 1) << r.out << r.err;
    EXPECT_TRUE(says(r, "FAIL: .*: [1-9][0-9]* mismatches against Embree")) << r.out;
}

TEST_F(CiGate, FailsWithACounterRegressionWhenSkipsAreLost) {
    const CliResult r = faulty_gate("full");
    EXPECT_EQ(r.status, 1) << r.out << r.err;
    EXPECT_TRUE(says(r, "FAIL: .*: (node_visits|prim_tests)_per_ray .*: worse by")) << r.out;
    EXPECT_FALSE(says(r, "mismatches against Embree")) << "lost skips are still exact: " << r.out;
}

namespace {
/// The benchmark workflow's path (.github/workflows/benchmark.yml) on a two-row plan: each row
/// swept as shard K/2 by `lsbench` (shard 2 by `second`, in `environment`), the shards joined by
/// scripts/lsb merge, the merged folder gated with --results.
CliResult sharded_gate(const std::string& name, const std::string& second, const std::string& environment) {
    const auto& dir = *CiGate::dir;
    const std::string plan = (dir / "plan2.csv").string(), base = (dir / name).string();
    write_file(plan, "scene,accel,batches,res,bounces,view\n"
                     "sphereflake:3,\"ntree:N=4,d=3,leaf=16\",all,48,2,0\n"
                     "sphereflake:3,\"linespace:N=4,d=3,leaf=16\",all,48,2,0\n");
    const std::string sweep = " sweep --plan " + plan + " --threads 2 --repetitions 1 --min-time 0.01 --out " + base;
    for (const std::string& shard : {std::string(LSB_LSBENCH) + sweep + "-1 --shard 1/2",
                                     environment + second + sweep + "-2 --shard 2/2"}) {
        const CliResult r = run_command(shard + " >/dev/null");
        if (r.status != 0 && r.status != 1) return r;
    }
    const CliResult merged = run_command("python3 " LSB_SOURCE_DIR "/scripts/lsb merge " + base + " " + base + "-1 " +
                                         base + "-2");
    if (merged.status != 0) return merged;
    return run_command("python3 " LSB_SOURCE_DIR "/scripts/lsb gate --results " + base + " --baseline " +
                       (dir / "baseline.csv").string());
}
}  // namespace

TEST_F(CiGate, GatesTheMergedShardsOfASweepItDidNotRun) {
    const CliResult healthy = sharded_gate("merged-healthy", LSB_LSBENCH, "");
    EXPECT_EQ(healthy.status, 0) << healthy.out << healthy.err;
    EXPECT_TRUE(says(healthy, "ci-gate: 8 rows")) << healthy.out;  // 2 rows x 4 batches
    EXPECT_TRUE(says(healthy, "\nci-gate: PASS\n")) << healthy.out;
    // The shard holding the line space is the second: a fault there fails the merged gate.
    const CliResult broken = sharded_gate("merged-broken", LSB_LSBENCH_FAULTY, fault_environment("inverted"));
    EXPECT_EQ(broken.status, 1) << broken.out << broken.err;
    EXPECT_TRUE(says(broken, "FAIL: .*linespace.*: [1-9][0-9]* mismatches against Embree")) << broken.out;
}

TEST_F(CiGate, RefusesAResultsFolderThatIsNotASweeps) {
    const CliResult r = run_command("python3 " LSB_SOURCE_DIR "/scripts/lsb gate --results " + (*dir / "none").string());
    EXPECT_NE(r.status, 0);
    EXPECT_TRUE(std::regex_search(r.err, std::regex("has no results.csv"))) << r.err;
}
