// harness/commands/commands.h, in process: record writes a ray folder (record_command.cpp),
// verify accepts a correct structure on it (verify_command.cpp), trace writes its hits and check
// finds them equal to Embree's (trace_command.cpp, check_command.cpp), and stats builds the
// structures (stats_command.cpp); a hit file of a broken structure is caught by check. The
// other commands have their own tests: bench (test_bench.cpp), sweep (test_sweep.cpp), render
// (test_render.cpp), update (test_update.cpp), calibrate and explain (test_cost_model.cpp).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "harness/commands/commands.h"
#include "rays/batch_file.h"
#include "rays/hit_file.h"
#include "tests/support/temp_files.h"

namespace lsb {
namespace {

using namespace lsb::testing;

namespace fs = std::filesystem;

/// A small recorded ray folder of sphereflake:1.
std::string record(const TempDir& dir) {
    RecordOptions o;
    o.scene = "sphereflake:1";
    o.out = dir.file("rays");
    o.resolution = 16;
    o.bounces = 1;
    o.threads = 1;
    EXPECT_EQ(run_record(o), 0);
    return o.out;
}

TEST(Commands, RecordThenVerifyTraceAndCheckAgree) {
    TempDir dir("lsb_test_commands");
    const std::string rays = record(dir);
    std::vector<std::string> files;
    for (const auto& e : fs::directory_iterator(rays)) files.push_back(e.path().filename().string());
    EXPECT_GE(files.size(), 3u) << "primary, bounce1 and shadow";

    VerifyOptions v;
    v.scene = "sphereflake:1", v.rays = rays, v.accels = {"bruteforce", "ntree:N=4,d=2"}, v.threads = 1;
    v.csv = dir.file("verify.csv");
    EXPECT_EQ(run_verify(v), 0);
    EXPECT_TRUE(fs::exists(v.csv));

    TraceOptions t;
    t.scene = "sphereflake:1", t.rays = rays, t.accel = "grid:res=8", t.out = dir.file("hits"), t.threads = 1;
    EXPECT_EQ(run_trace(t), 0);
    ASSERT_TRUE(fs::exists(t.out));
    CheckOptions c;
    c.scene = "sphereflake:1", c.rays = rays, c.hits = t.out, c.threads = 1;
    EXPECT_EQ(run_check(c), 0) << "the grid's hits are Embree's";

    StatsOptions s;
    s.scene = "sphereflake:1", s.accels = {"linespace:N=4,d=2"}, s.threads = 1;
    EXPECT_EQ(run_stats(s), 0);
}

TEST(Commands, CheckCatchesAHitFileThatIsWrong) {
    TempDir dir("lsb_test_commands");
    const std::string rays = record(dir);
    TraceOptions t;
    t.scene = "sphereflake:1", t.rays = rays, t.accel = "bruteforce", t.out = dir.file("hits"), t.threads = 1,
    t.batches = {"primary"};
    ASSERT_EQ(run_trace(t), 0);
    const RayBatch primary = read_batch(batch_path(rays, BatchKind::primary));
    const std::string path = hits_path(t.out, BatchKind::primary);
    std::vector<HitRecord> hits = read_hits(path, primary);
    std::size_t i = 0;
    while (i < hits.size() && hits[i].prim == kHitMiss) ++i;
    ASSERT_LT(i, hits.size()) << "no hit to break: the test tests nothing";
    hits[i] = HitRecord{};  // a hit missed
    write_hits(path, primary, hits);
    CheckOptions c;
    c.scene = "sphereflake:1", c.rays = rays, c.hits = t.out, c.threads = 1, c.batches = {"primary"};
    EXPECT_EQ(run_check(c), 1);
}

}  // namespace
}  // namespace lsb
