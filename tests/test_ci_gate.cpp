// The CI gate (scripts/ci-gate) fails on a broken traversal: wrong line-space skips give
// mismatches against Embree, lost skips make the cost counters regress past the baseline.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace fs = std::filesystem;

namespace {

struct CiGate : ::testing::Test {
    static inline fs::path dir;
    static void SetUpTestSuite() {
        dir = fs::temp_directory_path() / ("lsb_gate_" + std::to_string(::getpid()));
        fs::create_directories(dir);
        std::ofstream plan(dir / "plan.csv");
        plan << "scene,accel,batches,res,bounces,view\n"
             << "sphereflake:3,\"linespace:N=4,d=3\",all,48,2,0\n";
        plan.close();
        ASSERT_EQ(gate("", "--refresh-baseline"), 0);  // the healthy structure is the baseline
    }
    static void TearDownTestSuite() { fs::remove_all(dir); }

    /// Exit status of scripts/ci-gate on the one-row plan, with an optional fault injected.
    static int gate(const std::string& fault, const std::string& extra = "") {
        const std::string env = fault.empty() ? "" : "LSB_FAULT_INJECTION=" + fault + " ";
        const std::string cmd = env + "python3 " LSB_SOURCE_DIR "/scripts/ci-gate --lsbench " LSB_LSBENCH +
                                std::string(" --plan ") + (dir / "plan.csv").string() + " --baseline " +
                                (dir / "baseline.csv").string() + " --repetitions 1 --min-time 0.01 " + extra +
                                " >" + (dir / "gate.log").string() + " 2>&1";
        const int st = std::system(cmd.c_str());
        return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    }
};

}  // namespace

TEST_F(CiGate, PassesOnTheHealthyTraversal) { EXPECT_EQ(gate(""), 0); }

TEST_F(CiGate, FailsWhenSkipsAreWrong) { EXPECT_EQ(gate("linespace-inverted"), 1); }

TEST_F(CiGate, FailsWhenSkipsAreLost) { EXPECT_EQ(gate("linespace-full"), 1); }
