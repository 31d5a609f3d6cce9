// Exit codes that mean what they say, end to end: verify refuses a tolerance that is not a
// number (2); the CI gate fails (1) for the reason it prints, each reason on its own; and
// scripts/run fails when its report cannot be written instead of hiding it. (verify and sweep
// exiting 1 on a mismatch need a structure that is wrong on purpose: no input makes a correct
// structure disagree with Embree beyond the rule, so that is left to the test-only fault
// injection of the CI gate's own test.)
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "tests/support/lsbench_process.h"

namespace fs = std::filesystem;

namespace {

std::string read_text(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

/// Exit status of a shell command, its output in `log`.
int run(const std::string& command, const fs::path& log) {
    const int st = std::system((command + " >" + log.string() + " 2>&1").c_str());
    return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
}

struct ExitCodes : ::testing::Test {
    static inline fs::path dir;
    static void SetUpTestSuite() {
        dir = fs::temp_directory_path() / ("lsb_exit_codes_" + std::to_string(::getpid()));
        fs::create_directories(dir);
    }
    static void TearDownTestSuite() {
        std::error_code ec;
        fs::remove_all(dir, ec);
    }
    static fs::path write(const std::string& name, const std::string& text) {
        std::ofstream(dir / name) << text;
        return dir / name;
    }
};

TEST_F(ExitCodes, VerifyRefusesAToleranceThatIsNotANumberAtLeastZero) {
    const fs::path rays = dir / "rays";
    ASSERT_EQ(lsb::testing::lsbench("record --scene sphereflake:1 --out " + rays.string() + " --res 8 --bounces 0").status, 0);
    for (const char* bad : {"nan", "-1", "inf"}) {
        SCOPED_TRACE(bad);
        lsb::testing::expect_input_error(
            lsb::testing::lsbench("verify --scene sphereflake:1 --rays " + rays.string() + " --accel grid --tolerance " + bad),
            "--tolerance");
    }
    EXPECT_EQ(lsb::testing::lsbench("verify --scene sphereflake:1 --rays " + rays.string() + " --accel grid --tolerance 0")
                  .status,
              0);
}

// ---- the CI gate ----------------------------------------------------------------------------

struct CiGateReasons : ExitCodes {
    /// scripts/lsb gate on `plan` against `baseline`; its output in `log`, its sweep in a fresh folder.
    static int gate(const fs::path& plan, const fs::path& baseline, const std::string& log, const std::string& extra = "") {
        static int runs = 0;
        const fs::path out = dir / ("gate_out_" + std::to_string(++runs));
        return run("python3 " LSB_SOURCE_DIR "/scripts/lsb gate --lsbench " LSB_LSBENCH " --plan " + plan.string() +
                       " --baseline " + baseline.string() + " --out " + out.string() +
                       " --repetitions 1 --min-time 0.01 " + extra,
                   dir / log);
    }
    /// A copy of the baseline with `python` applied to its rows (a list of dicts, `rows`).
    static fs::path edited_baseline(const std::string& name, const std::string& python) {
        const fs::path out = dir / name;
        const fs::path script = write(name + ".py",
                                      "import csv, sys\n"
                                      "rows = list(csv.DictReader(open(sys.argv[1])))\n" +
                                          python +
                                          "\nw = csv.DictWriter(open(sys.argv[2], 'w', newline=''), fieldnames=list(rows[0].keys()), "
                                          "lineterminator='\\n')\nw.writeheader()\nw.writerows(rows)\n");
        EXPECT_EQ(run("python3 " + script.string() + " " + (dir / "baseline.csv").string() + " " + out.string(),
                      dir / (name + ".log")),
                  0);
        return out;
    }
    static void SetUpTestSuite() {
        ExitCodes::SetUpTestSuite();
        write("plan.csv", "scene,accel,batches,res,bounces,view\nsphereflake:2,grid,primary;shadow,16,1,0\n");
        ASSERT_EQ(gate(dir / "plan.csv", dir / "baseline.csv", "refresh.log", "--refresh-baseline"), 0)
            << read_text(dir / "refresh.log");
    }
    static std::string log(const std::string& name) { return read_text(dir / name); }
};

TEST_F(CiGateReasons, PassesAgainstItsOwnBaseline) {
    EXPECT_EQ(gate(dir / "plan.csv", dir / "baseline.csv", "pass.log"), 0) << log("pass.log");
    EXPECT_NE(log("pass.log").find("ci-gate: PASS"), std::string::npos) << log("pass.log");
}

TEST_F(CiGateReasons, FailsOnACounterWorseThanTheBaseline) {
    const fs::path baseline = edited_baseline(
        "better_baseline.csv", "for r in rows:\n    r['node_visits_per_ray'] = str(float(r['node_visits_per_ray']) * 0.9)");
    EXPECT_EQ(gate(dir / "plan.csv", baseline, "worse.log"), 1) << log("worse.log");
    const std::string text = log("worse.log");
    EXPECT_NE(text.find("FAIL: sphereflake:2 grid:res=0 primary view 0: node_visits_per_ray"), std::string::npos) << text;
    EXPECT_NE(text.find("worse by 11.1 %"), std::string::npos) << text;
    EXPECT_NE(text.find("ci-gate: FAIL (2 problems)"), std::string::npos) << "primary and shadow, nothing else: " << text;
}

TEST_F(CiGateReasons, FailsOnABaselineRowMissingFromTheRun) {
    const fs::path baseline = edited_baseline(
        "extra_row_baseline.csv", "extra = dict(rows[0]); extra['batch'] = 'bounce1'; rows.append(extra)");
    EXPECT_EQ(gate(dir / "plan.csv", baseline, "missing.log"), 1) << log("missing.log");
    EXPECT_NE(log("missing.log").find("FAIL: sphereflake:2 grid:res=0 bounce1 view 0: in the baseline, missing from this run"),
              std::string::npos)
        << log("missing.log");
}

TEST_F(CiGateReasons, FailsOnACounterThatAppears) {
    const fs::path baseline =
        edited_baseline("no_counter_baseline.csv", "for r in rows:\n    r['prim_tests_per_ray'] = ''");
    EXPECT_EQ(gate(dir / "plan.csv", baseline, "appears.log"), 1) << log("appears.log");
    EXPECT_NE(log("appears.log").find("prim_tests_per_ray was empty, is now"), std::string::npos) << log("appears.log");
}

TEST_F(CiGateReasons, FailsOnARowThatIsNotOk) {
    // A 1-byte memory budget: the structure is refused, the row's status is "failed".
    const fs::path plan =
        write("refused_plan.csv",
              "scene,accel,batches,res,bounces,view,memory_budget\nsphereflake:2,grid,primary;shadow,16,1,0,1\n");
    EXPECT_EQ(gate(plan, dir / "baseline.csv", "refused.log"), 1) << log("refused.log");
    EXPECT_NE(log("refused.log").find("FAIL: sphereflake:2 grid:res=0 primary view 0: status failed"), std::string::npos)
        << log("refused.log");
}

// ---- scripts/run ----------------------------------------------------------------------------

TEST_F(ExitCodes, ScriptsRunFailsWhenTheReportCannotBeWritten) {
    const fs::path plan = write("run_plan.csv", "scene,accel,batches,res,bounces,view\nsphereflake:1,grid,primary,8,0,0\n");
    const std::string build_dir = fs::path(LSB_LSBENCH).parent_path().parent_path().string();
    auto scripts_run = [&](const fs::path& out, const std::string& log) {
        return run("SKIP_SETUP=1 BUILD_DIR=" + build_dir + " PLAN=" + plan.string() + " OUT=" + out.string() +
                       " bash " LSB_SOURCE_DIR "/scripts/run",
                   dir / log);
    };
    EXPECT_EQ(scripts_run(dir / "run_ok", "run_ok.log"), 0) << read_text(dir / "run_ok.log");
    EXPECT_TRUE(fs::exists(dir / "run_ok" / "report.md"));

    fs::create_directories(dir / "run_blocked" / "report.md");  // a folder where the report goes
    const int status = scripts_run(dir / "run_blocked", "run_blocked.log");
    const std::string text = read_text(dir / "run_blocked.log");
    EXPECT_NE(status, 0) << text;
    EXPECT_NE(text.find("run: FAIL: the report could not be written"), std::string::npos) << text;
    EXPECT_TRUE(fs::exists(dir / "run_blocked" / "results.csv")) << "the sweep itself ran";
}

}  // namespace
