// lsbench's outer contract (HARNESS.md): bad input is a one-line error and exit status 2,
// never a crash; a mismatch against Embree is exit status 1 (shown with lsbench_faulty's
// broken line space); verify prints one line per structure and batch.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <regex>
#include <sstream>
#include <string>

#include "tests/support/lsbench_process.h"
#include "tests/support/results_rows.h"
#include "tests/support/temp_files.h"

namespace fs = std::filesystem;
using namespace lsb::testing;

namespace {

struct Cli : ::testing::Test {
    static inline std::unique_ptr<TempDir> temp;
    static inline fs::path dir;
    static void SetUpTestSuite() {
        temp = std::make_unique<TempDir>("lsb_cli");
        dir = temp->path();
        const CliResult r = lsbench("record --scene sphereflake:2 --out " + (dir / "sf2").string() + " --res 32 --bounces 3");
        ASSERT_EQ(r.status, 0) << r.err;
        // Level 3 has the inner nodes where a broken line space shows (level 2 is too small).
        const CliResult r3 = lsbench("record --scene sphereflake:3 --out " + sf3_rays() + " --res 24 --bounces 1");
        ASSERT_EQ(r3.status, 0) << r3.err;
    }
    static void TearDownTestSuite() { temp.reset(); }
    static std::string rays() { return (dir / "sf2").string(); }
    static std::string sf3_rays() { return (dir / "sf3").string(); }
};

}  // namespace

TEST_F(Cli, HelpListsCommandsAndStructures) {
    const CliResult r = lsbench("--help");
    EXPECT_EQ(r.status, 0);
    for (const char* w : {"record", "verify", "bench", "sweep", "render", "linespace", "octree", "grid", "embree"})
        EXPECT_NE(r.out.find(w), std::string::npos) << w;
}

TEST_F(Cli, RecordWritesEveryBatch) {
    for (const char* b : {"primary", "bounce1", "bounce2", "bounce3", "shadow"})
        EXPECT_TRUE(fs::exists(dir / "sf2" / (std::string(b) + ".rays"))) << b;
    EXPECT_FALSE(fs::exists(dir / "sf2" / "bounce4.rays"));
}

TEST_F(Cli, VerifyBruteforcePrintsOneLinePerBatch) {
    const CliResult r = lsbench("verify --scene sphereflake:2 --rays " + rays() + " --accel bruteforce");
    EXPECT_EQ(r.status, 0) << r.err;
    const std::regex line(R"(verify bruteforce (primary|bounce[1-3]|shadow): \d+ rays, 0 mismatches, \d+ ties)");
    int lines = 0;
    std::istringstream in(r.out);
    for (std::string l; std::getline(in, l);) {
        EXPECT_TRUE(std::regex_match(l, line)) << l;
        ++lines;
    }
    EXPECT_EQ(lines, 5);
}

TEST_F(Cli, UnknownStructureIsAnInputError) {
    expect_input_error(lsbench("verify --scene sphereflake:2 --rays " + rays() + " --accel kdtree"), "accepted:");
    expect_input_error(lsbench("verify --scene sphereflake:2 --rays " + rays() + " --accel ntree:N=99"), "out of range");
    expect_input_error(lsbench("verify --scene sphereflake:2 --rays " + rays() + " --accel grid:foo=1"), "grid");
}

TEST_F(Cli, MissingFilesAreInputErrors) {
    expect_input_error(lsbench("verify --scene sphereflake:2 --rays /nonexistent/rays --accel embree"), "/nonexistent/rays");
    expect_input_error(lsbench("record --scene /nonexistent/mesh.obj --out " + (dir / "x").string()), "/nonexistent/mesh.obj");
    expect_input_error(lsbench("record --scene nosuchscene --out " + (dir / "x").string()), "nosuchscene");
    expect_input_error(lsbench("verify --scene sphereflake:2 --rays " + rays() + " --accel embree --batch bounce9"),
                       "bounce9");
}

TEST_F(Cli, ForeignAndCorruptBatchesAreInputErrors) {
    expect_input_error(lsbench("verify --scene sphereflake:1 --rays " + rays() + " --accel embree"), "another scene");
    const fs::path bad = dir / "corrupt";
    fs::create_directories(bad);
    fs::copy_file(dir / "sf2" / "primary.rays", bad / "primary.rays", fs::copy_options::overwrite_existing);
    {
        std::fstream f(bad / "primary.rays", std::ios::in | std::ios::out | std::ios::binary);
        f.seekp(200);
        f.write("garbage!", 8);
    }
    expect_input_error(lsbench("verify --scene sphereflake:2 --rays " + bad.string() + " --accel embree"), "corrupt");
    fs::resize_file(bad / "primary.rays", 100);
    expect_input_error(lsbench("verify --scene sphereflake:2 --rays " + bad.string() + " --accel embree"), "truncated");
}

TEST_F(Cli, BadArgumentsAreInputErrors) {
    expect_input_error(lsbench("record --scene sphereflake:2 --out " + (dir / "y").string() + " --res 0"), "--res");
    expect_input_error(lsbench("record --scene sphereflake:2 --out " + (dir / "y").string() + " --bounces 11"), "--bounces");
    expect_input_error(lsbench("record --scene sphereflake:2 --out " + (dir / "y").string() + " --view 7"), "--view");
    const std::string rec = "record --scene sphereflake:2 --out " + (dir / "y").string();
    expect_input_error(lsbench(rec + " --workload mirror"), "--workload 'mirror'");
    expect_input_error(lsbench(rec + " --workload all --ao-rays 0"), "--ao-rays 0");
    expect_input_error(lsbench(rec + " --workload all --ao-distance -0.5"), "--ao-distance");
    expect_input_error(lsbench(rec + " --workload all --diffuse-bounces 11"), "--diffuse-bounces 11");
    expect_input_error(lsbench("verify --scene sphereflake:2 --rays " + rays() + " --accel grid --batch diffuse0"),
                       "unknown batch 'diffuse0'");
    expect_input_error(lsbench("record --scene sphereflake:2 --out /proc/lsb_cannot_write"), "/proc/lsb_cannot_write");
    expect_input_error(lsbench("verify --scene sphereflake:2"), "required");
    expect_input_error(lsbench("frobnicate"), "frobnicate");
}

/// The mismatch counts of verify's lines "verify <structure> <batch>: R rays, M mismatches, T ties".
std::vector<int> mismatches_of(const std::string& verify_output) {
    const std::regex line(R"(verify \S+ \S+: \d+ rays, (\d+) mismatches, \d+ ties)");
    std::vector<int> out;
    for (std::sregex_iterator it(verify_output.begin(), verify_output.end(), line), end; it != end; ++it)
        out.push_back(std::stoi((*it)[1]));
    return out;
}

TEST_F(Cli, StatsPrintsMemoryByPartAndTheShape) {
    const CliResult r = lsbench("stats --scene sphereflake:2 --accel ntree:N=4,d=2,leaf=4 --accel linespace:N=4,d=2,dense=1");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("ntree:N=4,d=2,leaf=4: built in"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("memory leaf blocks"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("inner nodes: "), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("line spaces: "), std::string::npos) << r.out;
    expect_input_error(lsbench("stats --scene sphereflake:2 --accel ntree:dense=2"), "dense=2");
}

TEST_F(Cli, AnApproximateStructureReportsItsErrorAndRefusesClosestHit) {
    const std::string v = "verify --scene sphereflake:3 --rays " + sf3_rays() + " --accel linespace:N=4,d=3,leaf=16,approx=2";
    const CliResult r = lsbench(v + " --batch shadow --csv " + (dir / "approx.csv").string());
    ASSERT_EQ(r.status, 0) << r.err;  // its error is reported, not failed
    EXPECT_NE(r.out.find("shadow: 1878 rays, approximate: "), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("false occlusions"), std::string::npos) << r.out;
    const auto rows = read_rows(dir / "approx.csv");
    ASSERT_EQ(rows.size(), 1u);
    EXPECT_FALSE(rows[0].at("false_occlusions").empty());
    EXPECT_EQ(rows[0].at("false_visibilities"), "0");
    EXPECT_EQ(rows[0].at("mismatches"), "");
    expect_input_error(lsbench(v + " --batch primary"), "answers any-hit batches (shadow, ao) only");
    expect_input_error(lsbench("verify --scene sphereflake:3 --rays " + sf3_rays() +
                               " --accel linespace:N=4,d=3,approx=2,mode=table"),
                       "approx=2 goes with mode=paper");
}

TEST_F(Cli, VerifyExitsOneOnAMismatch) {
    const std::string args = "verify --scene sphereflake:3 --rays " + sf3_rays() + " --accel linespace:N=4,d=3,leaf=16";
    const CliResult r = faulty_lsbench("inverted", args);
    EXPECT_EQ(r.status, 1) << r.out << r.err;
    const std::vector<int> counts = mismatches_of(r.out);
    EXPECT_EQ(counts.size(), 3u) << r.out;  // primary, bounce1, shadow
    int total = 0;
    for (int m : counts) total += m;
    EXPECT_GT(total, 0) << r.out;
}

TEST_F(Cli, SweepExitsOneWhenARowMismatches) {
    const std::string plan = write_file(dir / "mismatch_plan.csv", "scene,accel,batches,res,bounces,view\n"
                                                                   "sphereflake:3,\"linespace:N=4,d=3,leaf=16\",all,24,1,0\n");
    const fs::path out = dir / "mismatch_sweep";
    const CliResult r = faulty_lsbench("inverted", "sweep --plan " + plan + " --out " + out.string() +
                                                       " --repetitions 1 --min-time 0.01");
    EXPECT_EQ(r.status, 1) << r.out << r.err;
    bool mismatch_row = false;
    for (const CsvRow& row : read_rows(out / "results.csv"))
        mismatch_row |= row.at("status") == "mismatch" && std::stoi(row.at("mismatches")) > 0;
    EXPECT_TRUE(mismatch_row) << "results.csv has no row with status 'mismatch'";
}

TEST_F(Cli, FaultyLsbenchWithoutAFaultIsLsbench) {
    // What the fault tests blame on the fault must come from it alone: unbroken, the test
    // program's linespace gives lsbench's answers, counters, memory and row keys.
    const std::string args = "verify --scene sphereflake:3 --rays " + sf3_rays() +
                             " --accel linespace:N=4,d=3,leaf=16 --accel linespace:N=4,d=2,leaf=16,share=10 --csv ";
    const CliResult real = lsbench(args + (dir / "real.csv").string());
    const CliResult test = faulty_lsbench("", args + (dir / "test.csv").string());
    ASSERT_EQ(real.status, 0) << real.err;
    ASSERT_EQ(test.status, 0) << test.err;
    EXPECT_EQ(test.out, real.out);
    const std::vector<CsvRow> want = read_rows(dir / "real.csv"), got = read_rows(dir / "test.csv");
    ASSERT_EQ(got.size(), want.size());
    ASSERT_EQ(got.size(), 6u);  // 2 structures x 3 batches
    for (std::size_t i = 0; i < got.size(); ++i)
        for (const char* column : {"structure", "params", "batch", "rays", "memory_bytes", "node_visits_per_ray",
                                   "prim_tests_per_ray", "ls_lookups_per_ray", "ls_skips_per_ray", "mismatches",
                                   "ties", "status"})
            EXPECT_EQ(got[i].at(column), want[i].at(column)) << "row " << i << " " << column;
}

TEST_F(Cli, FaultyLsbenchRefusesAnUnknownFault) {
    const CliResult r = faulty_lsbench("sometimes", "--help");
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("LSB_FAULTY_LINESPACE='sometimes' (accepted: full, inverted, or unset)"), std::string::npos)
        << r.err;
}
