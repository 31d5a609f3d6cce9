// lsbench's outer contract (HARNESS.md): bad input is a one-line error and exit status 2,
// never a crash; verify prints one line per structure and batch.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <regex>
#include <sstream>
#include <string>

#include "tests/support/lsbench_process.h"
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
    }
    static void TearDownTestSuite() { temp.reset(); }
    static std::string rays() { return (dir / "sf2").string(); }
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
    expect_input_error(lsbench("record --scene sphereflake:2 --out /proc/lsb_cannot_write"), "/proc/lsb_cannot_write");
    expect_input_error(lsbench("verify --scene sphereflake:2"), "required");
    expect_input_error(lsbench("frobnicate"), "frobnicate");
}

