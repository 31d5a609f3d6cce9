// lsbench sweep: plans are checked up front with line numbers; a sweep verifies, times and
// appends row by row; an interrupted sweep resumed with --resume ends with the same rows as
// an uninterrupted one; a structure that refuses is a "failed" row, not the end of the sweep.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "core/error.h"
#include "harness/commands/commands.h"
#include "harness/results_csv.h"
#include "harness/sweep_plan.h"
#include "tests/support/lsbench_process.h"
#include "tests/support/results_rows.h"
#include "tests/support/temp_files.h"

namespace {

namespace fs = std::filesystem;

// ---- plans ----

std::vector<lsb::PlanRow> parse(const std::string& text) {
    std::istringstream in(text);
    return lsb::parse_plan(in, "test.csv");
}

/// The InputError message of parsing `text` (empty when it parses).
std::string parse_error(const std::string& text) {
    try {
        parse(text);
    } catch (const lsb::InputError& e) {
        return e.what();
    }
    return {};
}

constexpr const char* kHeader = "scene,accel,batches,res,bounces,view\n";

TEST(SweepPlan, ParsesCommentsQuotedStructuresAndBatchLists) {
    const auto rows = parse(std::string("# the paper's bunny\n") + kHeader +
                            "bunny,\"linespace:N=9,d=3\",all,256,10,0\n"
                            "\n"
                            "  # a comment between rows\n"
                            "sphereflake:3, embree , primary;bounce2;shadow ,64,3,1\n");
    ASSERT_EQ(rows.size(), 2u);
    EXPECT_EQ(rows[0].line, 3);
    EXPECT_EQ(rows[0].accel.canonical(), "linespace:N=9,d=3");
    EXPECT_EQ(rows[0].batches.size(), 12u);  // primary, bounce1..10, shadow
    EXPECT_EQ(rows[0].resolution, 256);
    EXPECT_EQ(rows[0].lights, 3);
    EXPECT_EQ(rows[1].line, 6);
    EXPECT_EQ(rows[1].scene, "sphereflake:3");
    EXPECT_EQ(rows[1].accel.name, "embree");
    EXPECT_EQ(rows[1].batches,
              (std::vector<lsb::BatchKind>{lsb::BatchKind::primary, lsb::bounce_kind(2), lsb::BatchKind::shadow}));
    EXPECT_EQ(rows[1].view, 1);
}

TEST(SweepPlan, OptionalColumnsLightsAndMemoryBudget) {
    const auto rows = parse("scene,accel,batches,res,bounces,view,lights,memory_budget\n"
                            "bunny,embree,all,64,1,0,1,512M\n"
                            "bunny,grid,all,64,1,1,,\n");
    EXPECT_EQ(rows[0].lights, 1);
    EXPECT_EQ(rows[0].memory_budget_bytes, 512ull << 20);
    EXPECT_EQ(rows[1].lights, 3);
    EXPECT_EQ(rows[1].memory_budget_bytes, 0u);
}

TEST(SweepPlan, OptionalThreadsColumnKeysRowsByThreadCount) {
    const auto rows = parse("scene,accel,batches,res,bounces,view,threads\n"
                            "bunny,embree,all,64,1,0,1\n"
                            "bunny,embree,all,64,1,0,2\n"
                            "bunny,grid,all,64,1,0,\n");
    ASSERT_EQ(rows.size(), 3u);
    EXPECT_EQ(rows[0].threads, 1);
    EXPECT_EQ(rows[1].threads, 2) << "the same structure with another thread count is another row";
    EXPECT_EQ(rows[2].threads, 0) << "empty: the sweep's --threads";
    const std::string header = "scene,accel,batches,res,bounces,view,threads\n";
    const std::string zero = parse_error(header + "bunny,embree,all,64,1,0,0\n");
    EXPECT_NE(zero.find("threads 0 is out of range"), std::string::npos) << zero;
    EXPECT_NE(parse_error(header + "bunny,embree,all,64,1,0,two\n").find("threads 'two'"), std::string::npos);
    const std::string repeated = parse_error(header + "bunny,embree,all,64,1,0,2\nbunny,embree,primary,64,1,0,2\n");
    EXPECT_NE(repeated.find("threads 2 is already on line 2"), std::string::npos) << repeated;
}

TEST(SweepPlan, OptionalCacheColumnKeysRowsByCacheState) {
    const std::string header = "scene,accel,batches,res,bounces,view,threads,cache\n";
    const auto rows = parse(header + "bunny,embree,all,64,1,0,1,cold\nbunny,embree,all,64,1,0,1,warm\n"
                                     "bunny,grid,all,64,1,0,1,\n");
    ASSERT_EQ(rows.size(), 3u);
    EXPECT_EQ(rows[0].cache, lsb::CacheState::cold);
    EXPECT_EQ(rows[1].cache, lsb::CacheState::warm) << "the same structure warm is another row";
    EXPECT_EQ(rows[2].cache, lsb::CacheState::warm) << "empty: warm";
    const std::string bad = parse_error(header + "bunny,embree,all,64,1,0,1,lukewarm\n");
    EXPECT_NE(bad.find("line 2"), std::string::npos) << bad;
    EXPECT_NE(bad.find("neither warm nor cold"), std::string::npos) << bad;
    const std::string two = parse_error(header + "bunny,embree,all,64,1,0,2,cold\n");
    EXPECT_NE(two.find("one thread"), std::string::npos) << two;
    const std::string repeated = parse_error(header + "bunny,embree,all,64,1,0,1,cold\nbunny,embree,shadow,64,1,0,1,cold\n");
    EXPECT_NE(repeated.find("cold is already on line 2"), std::string::npos) << repeated;
}

TEST(SweepPlan, OptionalOrderColumnKeysRowsByRayOrder) {
    const std::string header = "scene,accel,batches,res,bounces,view,order\n";
    const auto rows = parse(header + "bunny,embree,all,64,1,0,tile8\nbunny,embree,all,64,1,0,recorded\n"
                                     "bunny,grid,all,64,1,0,\n");
    ASSERT_EQ(rows.size(), 3u);
    EXPECT_EQ(rows[0].order, lsb::RayOrder::tile8);
    EXPECT_EQ(rows[1].order, lsb::RayOrder::recorded) << "the same structure in another order is another row";
    EXPECT_FALSE(rows[2].order.has_value()) << "empty: the sweep's --order";
    const std::string bad = parse_error(header + "bunny,embree,all,64,1,0,tile16\n");
    EXPECT_NE(bad.find("line 2"), std::string::npos) << bad;
    EXPECT_NE(bad.find("accepted: recorded, sorted, tile8"), std::string::npos) << bad;
    const std::string repeated = parse_error(header + "bunny,embree,all,64,1,0,tile8\nbunny,embree,shadow,64,1,0,tile8\n");
    EXPECT_NE(repeated.find("order tile8 is already on line 2"), std::string::npos) << repeated;
}

TEST(SweepPlan, MalformedPlansNameTheLine) {
    const std::string row = "bunny,embree,all,64,3,0\n";
    {
        const std::string e = parse_error("scene,accel,batches,res,bounces,view,colour\n" + row);
        EXPECT_NE(e.find("line 1"), std::string::npos) << e;
        EXPECT_NE(e.find("unknown column 'colour'"), std::string::npos) << e;
    }
    EXPECT_NE(parse_error("scene,accel,batches,res,view\n" + row).find("missing column 'bounces'"), std::string::npos);
    const std::string bad_structure = parse_error(std::string(kHeader) + row + "bunny,octree:depth=99,all,64,3,0\n");
    EXPECT_NE(bad_structure.find("line 3"), std::string::npos) << bad_structure;
    EXPECT_NE(bad_structure.find("depth"), std::string::npos) << bad_structure;
    EXPECT_NE(parse_error(std::string(kHeader) + "# c\n" + row + "bunny,kdtree,all,64,3,0\n").find("line 4"),
              std::string::npos);
    const std::string bad_number = parse_error(std::string(kHeader) + "bunny,embree,all,6x4,3,0\n");
    EXPECT_NE(bad_number.find("line 2"), std::string::npos) << bad_number;
    EXPECT_NE(bad_number.find("res '6x4'"), std::string::npos) << bad_number;
    EXPECT_NE(parse_error(std::string(kHeader) + "bunny,embree,all,64,11,0\n").find("out of range"), std::string::npos);
    // An unquoted structure with commas splits into too many fields.
    const std::string unquoted = parse_error(std::string(kHeader) + "bunny,linespace:N=9,d=3,all,64,3,0\n");
    EXPECT_NE(unquoted.find("line 2: 7 fields"), std::string::npos) << unquoted;
    EXPECT_NE(parse_error(std::string(kHeader) + "bunny,embree,primary;bounce4,64,3,0\n").find("bounces=3"),
              std::string::npos);
    EXPECT_NE(parse_error(std::string(kHeader) + "bunny,embree,primary;reflections,64,3,0\n").find("unknown batch"),
              std::string::npos);
    const std::string repeated = parse_error(std::string(kHeader) + row + "bunny,embree,primary,128,3,0\n");
    EXPECT_NE(repeated.find("line 3"), std::string::npos) << repeated;
    EXPECT_NE(repeated.find("already on line 2"), std::string::npos) << repeated;
    EXPECT_NE(parse_error(kHeader).find("no rows"), std::string::npos);
    EXPECT_NE(parse_error("# only a comment\n").find("empty"), std::string::npos);
    EXPECT_NE(parse_error("scene,accel,batches,res,bounces,view,memory_budget\nbunny,embree,all,64,3,0,12T\n")
                  .find("memory_budget"),
              std::string::npos);
}

TEST(SweepPlan, RayFoldersNameSceneResolutionBouncesAndView) {
    auto rows = parse(std::string(kHeader) +
                      "sphereflake:3,embree,all,64,3,2\n/data/a.b/mesh.obj.gz,embree,all,8,0,0\nsparse:0.25,embree,all,8,0,1\n");
    EXPECT_EQ(lsb::ray_folder_name(rows[0]), "sphereflake_3-r64-b3-v2");
    EXPECT_EQ(lsb::ray_folder_name(rows[2]), "sparse_0_25-r8-b0-v1");  // a generated scene's dot is no path's
    const std::string path_name = lsb::ray_folder_name(rows[1]);
    EXPECT_EQ(path_name.rfind("mesh-", 0), 0u) << path_name;
    EXPECT_NE(path_name.find("-r8-b0-v0"), std::string::npos) << path_name;
}

TEST(SweepPlan, ShippedPlansParseAndTheirReadmeNamesThem) {
    const fs::path dir = fs::path(LSB_SOURCE_DIR) / "harness" / "plans";
    std::ifstream in(dir / "README.md");
    const std::string readme((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    int plans = 0;
    for (const auto& entry : fs::directory_iterator(dir)) {
        if (entry.path().extension() != ".csv") continue;
        ++plans;
        const std::string name = entry.path().filename().string();
        EXPECT_NO_THROW(lsb::read_plan(entry.path().string())) << name;
        EXPECT_NE(readme.find("`" + name + "`"), std::string::npos) << "harness/plans/README.md lacks " << name;
    }
    EXPECT_GE(plans, 6);
}

// ---- running sweeps ----

using lsb::testing::CsvRow;
using lsb::testing::read_rows;
using lsb::testing::spawn_lsbench;
using lsb::testing::wait_exit;

/// The columns a rerun must reproduce exactly (times, memory and dates may differ).
std::vector<std::string> deterministic(const CsvRow& r) {
    std::vector<std::string> out;
    for (const char* c : {"scene", "prims", "structure", "params", "batch", "view", "rays", "untraceable", "threads",
                          "node_visits_per_ray", "prim_tests_per_ray", "ls_lookups_per_ray", "ls_skips_per_ray",
                          "mismatches", "ties", "status"})
        out.push_back(r.at(c));
    return out;
}

std::size_t data_lines(const fs::path& csv) {
    std::ifstream in(csv);
    std::size_t n = 0;
    std::string line;
    while (std::getline(in, line)) ++n;
    return n > 0 ? n - 1 : 0;
}

/// A ground quad and a cube above it: every batch kind has rays, bounces included.
constexpr const char* kObj =
    "v -4 0 -4\nv 4 0 -4\nv 4 0 4\nv -4 0 4\n"
    "v -1 1 -1\nv 1 1 -1\nv 1 3 -1\nv -1 3 -1\nv -1 1 1\nv 1 1 1\nv 1 3 1\nv -1 3 1\n"
    "f 1 3 2\nf 1 4 3\n"
    "f 5 7 6\nf 5 8 7\nf 9 10 11\nf 9 11 12\nf 5 6 10\nf 5 10 9\n"
    "f 8 11 7\nf 8 12 11\nf 5 9 12\nf 5 12 8\nf 6 7 11\nf 6 11 10\n";

class SweepRun : public ::testing::Test {
protected:
    void SetUp() override {
        scene_ = (dir_ / "box on ground.obj").string();  // a path with a space, on purpose
        std::ofstream(scene_) << kObj;
    }

    std::string write_plan(const std::string& body) const {
        const std::string path = (dir_ / "plan.csv").string();
        std::ofstream(path) << "scene,accel,batches,res,bounces,view,memory_budget\n" << body;
        return path;
    }
    std::string row(const std::string& accel, const std::string& batches, int view, const std::string& budget = "") {
        return "\"" + scene_ + "\"," + accel + "," + batches + ",24,2," + std::to_string(view) + "," + budget + "\n";
    }

    /// A sweep of `plan_rows` into DIR/out that starts at 2 rounds and adds up to 12 until ±50 %.
    lsb::SweepOptions until_ci_options(const std::string& plan_rows) const {
        lsb::SweepOptions o;
        o.plan = write_plan(plan_rows);
        o.out = (dir_ / "out").string();
        o.repetitions = 2;
        o.min_time_s = 0.01;
        o.until_ci = 0.5;
        o.max_repetitions = 12;
        return o;
    }

    lsb::testing::TempDir dir_{"lsb_test_sweep"};
    std::string scene_;
};

TEST_F(SweepRun, VerifiesTimesAndRecordsARefusedStructureAsFailed) {
    lsb::SweepOptions o;
    o.plan = write_plan(row("embree", "all", 0) + row("bruteforce", "primary;shadow", 0) +
                        row("embree", "primary", 1, "1"));  // a 1-byte budget: Embree is refused
    o.out = (dir_ / "out").string();
    o.repetitions = 1;
    o.min_time_s = 0.01;
    ASSERT_EQ(lsb::run_sweep(o), 0);

    const std::vector<CsvRow> rows = read_rows(dir_ / "out" / "results.csv");
    ASSERT_EQ(rows.size(), 4u + 2u + 1u);
    for (std::size_t i = 0; i < 6; ++i) {
        EXPECT_EQ(rows[i].at("status"), "ok");
        EXPECT_EQ(rows[i].at("scene"), "box on ground");
        EXPECT_EQ(rows[i].at("mismatches"), "0") << "verified against Embree";
        EXPECT_FALSE(rows[i].at("ties").empty());
        EXPECT_FALSE(rows[i].at("mrays_per_s").empty()) << "timed";
        EXPECT_GT(std::stoull(rows[i].at("rays")), 0u);
    }
    EXPECT_EQ(rows[4].at("structure"), "bruteforce");
    EXPECT_FALSE(rows[4].at("prim_tests_per_ray").empty());
    EXPECT_TRUE(rows[0].at("prim_tests_per_ray").empty()) << "Embree counts nothing";
    EXPECT_EQ(rows[6].at("status"), "failed");
    EXPECT_EQ(rows[6].at("view"), "1");
    EXPECT_TRUE(rows[6].at("mrays_per_s").empty());
    EXPECT_TRUE(fs::exists(dir_ / "out" / "rays"));

    // The same folder again: refused without --resume; with it, nothing is redone.
    EXPECT_THROW(lsb::run_sweep(o), lsb::InputError);
    o.resume = true;
    EXPECT_EQ(lsb::run_sweep(o), 0);
    EXPECT_EQ(data_lines(dir_ / "out" / "results.csv"), rows.size());
}

/// UTC now as the `date` column writes it.
std::string utc_now() {
    return lsb::RunContext::current().date;
}

// A row's `date` is when it was timed, not when the sweep began: the sweep's start (its
// timing groups' prefix) is a second or more before a group timed for 1.2 s ends, and the
// second group's rows are timed a second or more after the first's.
TEST_F(SweepRun, EachRowCarriesTheTimeItWasTimed) {
    lsb::SweepOptions o;
    o.plan = write_plan(row("embree", "primary", 0) + row("embree", "primary", 1) +
                        row("embree", "shadow", 1, "1"));  // refused: a failed row
    o.out = (dir_ / "out").string();
    o.repetitions = 2;
    o.min_time_s = 0.6;  // per round: each group is timed for 1.2 s or more
    const std::string before = utc_now();
    ASSERT_EQ(lsb::run_sweep(o), 0);
    const std::string after = utc_now();
    const std::vector<CsvRow> rows = read_rows(dir_ / "out" / "results.csv");
    ASSERT_EQ(rows.size(), 3u);
    // In the order written: view 0's row, view 1's refused row (written when it failed), view 1's.
    const CsvRow &first = rows[0], &failed = rows[1], &second = rows[2];
    ASSERT_EQ(failed.at("status"), "failed");
    const std::string start = first.at("timing_group").substr(0, first.at("timing_group").find('#'));
    EXPECT_LE(before, start);
    EXPECT_GT(first.at("date"), start) << "the first group's timing ended 1.2 s or more after the start";
    EXPECT_GT(second.at("date"), first.at("date")) << "the second group was timed 1.2 s or more after the first";
    EXPECT_GE(failed.at("date"), first.at("date")) << "refused after the first group was timed";
    EXPECT_NE(first.at("timing_group"), second.at("timing_group"));
    for (const CsvRow& r : rows) EXPECT_LE(r.at("date"), after);
}

// `sweep --json`: Google Benchmark's JSON, which its own compare.py (Debian's libbenchmark-tools,
// installed by scripts/setup) reads: one entry per row and round named scene/structure/batch/
// threads:T, the rounds as repetitions (so the U-test pairs them), the commit in the context and
// the row's counters as user counters.
TEST_F(SweepRun, JsonOfTwoSweepsIsReadByGoogleBenchmarksCompare) {
    const char* compare = "/usr/share/benchmark/compare.py";
    if (!fs::exists(compare)) GTEST_SKIP() << "no " << compare << " (apt-get install libbenchmark-tools python3-scipy)";
    lsb::SweepOptions o;
    o.plan = write_plan(row("embree", "primary", 0) + row("\"ntree:N=3,d=2\"", "primary", 0));
    o.repetitions = 3;
    o.min_time_s = 0.01;
    o.threads = 1;
    for (const char* run : {"a", "b"}) {
        o.out = (dir_ / run).string();
        o.json = (dir_ / run).string() + ".json";
        ASSERT_EQ(lsb::run_sweep(o), 0);
    }
    std::ifstream in(dir_ / "a.json");
    const std::string json((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NE(json.find("\"name\": \"box on ground/ntree:N=3,d=2/primary/threads:1\""), std::string::npos) << json;
    EXPECT_EQ(json.find("round:"), std::string::npos) << "rounds are repetitions, not names";
    EXPECT_NE(json.find("\"repetition_index\": 2"), std::string::npos);
    EXPECT_NE(json.find("\"lsbench_git_sha\": "), std::string::npos);
    EXPECT_NE(json.find("\"caches\": "), std::string::npos);
    EXPECT_NE(json.find("\"node_visits_per_ray\": "), std::string::npos) << "the row's counters";
    EXPECT_NE(json.find("\"mismatches\": 0"), std::string::npos);

    const auto r = lsb::testing::run_command("/usr/bin/python3 " + std::string(compare) + " --no-color benchmarks " +
                                             (dir_ / "a.json").string() + " " + (dir_ / "b.json").string());
    ASSERT_EQ(r.status, 0) << r.out << r.err;
    for (const char* name : {"box on ground/embree/primary/threads:1", "box on ground/ntree:N=3,d=2/primary/threads:1"}) {
        EXPECT_NE(r.out.find(std::string(name) + "  "), std::string::npos) << r.out;
        EXPECT_NE(r.out.find(std::string(name) + "_pvalue"), std::string::npos) << "a U-test over the rounds\n" << r.out;
        EXPECT_NE(r.out.find("U Test, Repetitions: 3 vs 3"), std::string::npos) << r.out;
    }
    EXPECT_NE(r.out.find("OVERALL_GEOMEAN"), std::string::npos) << r.out;
}

TEST_F(SweepRun, RowsRunWithTheirOwnThreadCountAndResumeByIt) {
    lsb::SweepOptions o;
    const std::string path = (dir_ / "plan.csv").string();
    const std::string scene = "\"" + scene_ + "\"";
    std::ofstream(path) << "scene,accel,batches,res,bounces,view,threads\n"
                        << scene << ",\"ntree:N=3,d=2\",primary;shadow,24,2,0,1\n"
                        << scene << ",\"ntree:N=3,d=2\",primary;shadow,24,2,0,2\n";
    o.plan = path;
    o.out = (dir_ / "out").string();
    o.repetitions = 1;
    o.min_time_s = 0.01;
    ASSERT_EQ(lsb::run_sweep(o), 0);
    const std::vector<CsvRow> rows = read_rows(dir_ / "out" / "results.csv");
    ASSERT_EQ(rows.size(), 4u);
    EXPECT_EQ(rows[0].at("threads"), "1");
    EXPECT_EQ(rows[1].at("threads"), "1");
    EXPECT_EQ(rows[2].at("threads"), "2");
    EXPECT_EQ(rows[3].at("threads"), "2");
    for (const CsvRow& r : rows) {
        EXPECT_EQ(r.at("status"), "ok");
        EXPECT_EQ(r.at("mismatches"), "0");
    }
    // Same work whatever the thread count: the counters agree.
    EXPECT_EQ(rows[0].at("node_visits_per_ray"), rows[2].at("node_visits_per_ray"));
    EXPECT_EQ(rows[1].at("prim_tests_per_ray"), rows[3].at("prim_tests_per_ray"));
    o.resume = true;
    EXPECT_EQ(lsb::run_sweep(o), 0);
    EXPECT_EQ(data_lines(dir_ / "out" / "results.csv"), rows.size()) << "both thread counts count as finished";
}

TEST_F(SweepRun, RowsRunInTheirOwnRayOrderAndResumeByIt) {
    const std::string path = (dir_ / "plan.csv").string();
    const std::string rows = "\"" + scene_ + "\",\"linespace:N=4,d=2\",primary;bounce1;shadow,24,2,0,";
    std::ofstream(path) << "scene,accel,batches,res,bounces,view,order\n" << rows << "tile8\n" << rows << "\n";
    lsb::SweepOptions o;
    o.plan = path;
    o.out = (dir_ / "out").string();
    o.repetitions = 1;
    o.min_time_s = 0.01;
    o.order = "sorted";  // for the row that names none
    ASSERT_EQ(lsb::run_sweep(o), 0);
    const std::vector<CsvRow> out = read_rows(dir_ / "out" / "results.csv");
    ASSERT_EQ(out.size(), 6u);
    for (std::size_t i = 0; i < 6; ++i) {
        EXPECT_EQ(out[i].at("order"), i < 3 ? "tile8" : "sorted") << i;
        EXPECT_EQ(out[i].at("status"), "ok") << i;
        EXPECT_EQ(out[i].at("mismatches"), "0") << "verified against Embree in its own order";
        EXPECT_EQ(out[i].at("node_visits_per_ray"), out[i % 3 + 3].at("node_visits_per_ray")) << "the same rays";
    }
    bool pixels = false;
    for (const auto& e : fs::recursive_directory_iterator(dir_ / "out" / "rays"))
        pixels |= e.path().filename() == "shadow.pixels";
    EXPECT_TRUE(pixels) << "the recording writes pixel files";
    o.resume = true;
    ASSERT_EQ(lsb::run_sweep(o), 0);
    EXPECT_EQ(data_lines(dir_ / "out" / "results.csv"), 6u) << "both orders were done";
    o.resume = false;
    o.out = (dir_ / "out2").string();
    o.order = "zigzag";
    EXPECT_THROW(lsb::run_sweep(o), lsb::InputError) << "a bad --order fails before any work";
}

TEST_F(SweepRun, ColdAndWarmRowsOfOneStructureAreTwoRowsAndResumeByCacheState) {
    const std::string path = (dir_ / "plan.csv").string();
    const std::string rows = "\"" + scene_ + "\",\"ntree:N=4,d=2\",primary;shadow,24,2,0,1,";
    std::ofstream(path) << "scene,accel,batches,res,bounces,view,threads,cache\n" << rows << "warm\n" << rows << "cold\n";
    lsb::SweepOptions o;
    o.plan = path;
    o.out = (dir_ / "out").string();
    o.threads = 2;  // the rows' own threads column wins
    o.repetitions = 1;
    o.min_time_s = 0.01;
    ASSERT_EQ(lsb::run_sweep(o), 0);
    const std::vector<CsvRow> out = read_rows(dir_ / "out" / "results.csv");
    ASSERT_EQ(out.size(), 4u);
    EXPECT_EQ(out[0].at("cache"), "warm");
    EXPECT_EQ(out[2].at("cache"), "cold");
    EXPECT_EQ(out[2].at("mismatches"), "0");
    EXPECT_FALSE(out[2].at("mrays_per_s").empty());
    EXPECT_EQ(out[0].at("exact_tests_per_ray"), out[2].at("exact_tests_per_ray")) << "the same walks";
    // Lines are not compared: they depend on where each row's build landed modulo 64 bytes (under
    // ASan a whole line per ray apart on this small tree).
    EXPECT_LT(std::stod(out[0].at("misses_16m_per_ray")), std::stod(out[2].at("misses_16m_per_ray")));
    o.resume = true;
    ASSERT_EQ(lsb::run_sweep(o), 0);
    EXPECT_EQ(data_lines(dir_ / "out" / "results.csv"), 4u) << "both states were done";
    // Cold on two threads is refused before any work.
    std::ofstream(path) << "scene,accel,batches,res,bounces,view,cache\n" << "\"" + scene_ + "\",embree,primary,24,2,0,cold\n";
    o.out = (dir_ / "out2").string();
    o.resume = false;
    EXPECT_THROW(lsb::run_sweep(o), lsb::InputError);
    EXPECT_FALSE(fs::exists(dir_ / "out2" / "results.csv"));
}

TEST_F(SweepRun, UntilCiAddsRoundsUntilEveryPairedFrameIntervalDecides) {
    lsb::SweepOptions o = until_ci_options(row("embree", "primary;shadow", 0) +
                                           row("\"ntree:N=3,d=2\"", "primary;shadow", 0) +
                                           row("bruteforce", "primary;shadow", 1));
    o.ci_pairs = "all";
    ASSERT_EQ(lsb::run_sweep(o), 0);
    const std::vector<CsvRow> rows = read_rows(dir_ / "out" / "results.csv");
    ASSERT_EQ(rows.size(), 6u);
    std::map<std::string, std::set<std::string>> rounds_of_group;
    for (std::size_t i = 0; i < 4; ++i) {  // view 0: one group of two frames
        const int rounds = std::stoi(rows[i].at("repetitions"));
        EXPECT_GE(rounds, 6) << "no 95 % interval below 6 rounds";
        EXPECT_LE(rounds, 12);
        std::size_t listed = 1;
        for (char c : rows[i].at("round_mrays_per_s")) listed += c == ';';
        EXPECT_EQ(listed, std::size_t(rounds)) << "every round's rate is in the row";
        ASSERT_FALSE(rows[i].at("ci_halfwidth").empty());
        if (rounds < 12) {
            EXPECT_LE(std::stod(rows[i].at("ci_halfwidth")), 0.5) << "stopped before the cap: decided";
        }
        rounds_of_group[rows[i].at("timing_group")].insert(rows[i].at("repetitions"));
    }
    ASSERT_EQ(rounds_of_group.size(), 1u) << "one timing group per scene and ray folder";
    EXPECT_EQ(rounds_of_group.begin()->second.size(), 1u) << "a group's rows share its rounds";
    // View 1 has one frame: nothing to pair, its --repetitions rounds and no interval.
    EXPECT_EQ(rows[4].at("repetitions"), "2");
    EXPECT_TRUE(rows[4].at("ci_halfwidth").empty());
    EXPECT_NE(rows[4].at("timing_group"), rows[0].at("timing_group"));

    o.until_ci = 1.5;
    o.resume = true;
    EXPECT_THROW(lsb::run_sweep(o), lsb::InputError) << "a half-width of 150 %";
    o.until_ci = 0.1;
    o.max_repetitions = 1;
    EXPECT_THROW(lsb::run_sweep(o), lsb::InputError) << "a cap below --repetitions";
    o.max_repetitions = 12;
    o.ci_pairs = "some";
    EXPECT_THROW(lsb::run_sweep(o), lsb::InputError) << "--ci-pairs is params or all";
}

TEST_F(SweepRun, UntilCiByParamsPairsALineSpaceWithItsNtreeOnly) {
    const lsb::SweepOptions o = until_ci_options(row("embree", "primary;shadow", 0) +
                                                 row("\"ntree:N=3,d=2\"", "primary;shadow", 0) +
                                                 row("\"linespace:N=3,d=2\"", "primary;shadow", 0));
    ASSERT_EQ(lsb::run_sweep(o), 0);
    const std::vector<CsvRow> rows = read_rows(dir_ / "out" / "results.csv");
    ASSERT_EQ(rows.size(), 6u);
    EXPECT_TRUE(rows[0].at("ci_halfwidth").empty()) << "Embree has no partner of its parameters";
    for (std::size_t i = 2; i < 6; ++i) {
        ASSERT_FALSE(rows[i].at("ci_halfwidth").empty()) << rows[i].at("structure");
        EXPECT_GE(std::stoi(rows[i].at("repetitions")), 6);
        if (std::stoi(rows[i].at("repetitions")) < 12) {
            EXPECT_LE(std::stod(rows[i].at("ci_halfwidth")), 0.5);
        }
    }
}

TEST_F(SweepRun, BadPlanIsRefusedBeforeAnyWork) {
    lsb::SweepOptions o;
    o.plan = write_plan(row("embree", "all", 0) + row("grid:res=9999", "all", 0));
    o.out = (dir_ / "out").string();
    try {
        lsb::run_sweep(o);
        FAIL() << "the plan has a bad structure";
    } catch (const lsb::InputError& e) {
        EXPECT_NE(std::string(e.what()).find("line 3"), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(dir_ / "out")) << "nothing written before the plan is checked";
}

TEST_F(SweepRun, KilledSweepResumedGivesTheRowsOfAnUninterruptedOne) {
    const std::string plan = write_plan(row("embree", "all", 0) + row("bruteforce", "all", 0) +
                                        row("embree", "all", 1) + row("bruteforce", "all", 1) +
                                        row("embree", "all", 2, "1"));  // the last one is refused
    const std::vector<std::string> timing = {"--repetitions", "1", "--min-time", "0.05"};
    const auto sweep_args = [&](const fs::path& out, bool resume) {
        std::vector<std::string> a = {"sweep", "--plan", plan, "--out", out.string()};
        a.insert(a.end(), timing.begin(), timing.end());
        if (resume) a.push_back("--resume");
        return a;
    };
    const std::string log = (dir_ / "lsbench.log").string();
    const std::size_t total_rows = 4 * 4 + 4;  // 4 rows of 4 batches, and 4 failed batches

    // Interrupted: SIGKILL once the first rows are in results.csv.
    const fs::path interrupted = dir_ / "interrupted";
    const pid_t child = spawn_lsbench(sweep_args(interrupted, false), log);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (data_lines(interrupted / "results.csv") < 2 && std::chrono::steady_clock::now() < deadline)
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    ::kill(child, SIGKILL);
    EXPECT_EQ(wait_exit(child), -SIGKILL);
    const std::size_t at_kill = data_lines(interrupted / "results.csv");
    ASSERT_GE(at_kill, 2u);
    ASSERT_LT(at_kill, total_rows) << "the sweep ended before it was killed; the test proves nothing";
    // As if the kill had cut a row short: resume must drop the partial line.
    std::ofstream(interrupted / "results.csv", std::ios::app) << "box on ground.obj,14,embree,,bounce";

    EXPECT_EQ(wait_exit(spawn_lsbench(sweep_args(interrupted, true), log)), 0);
    const fs::path whole = dir_ / "whole";
    EXPECT_EQ(wait_exit(spawn_lsbench(sweep_args(whole, false), log)), 0);

    const std::vector<CsvRow> resumed = read_rows(interrupted / "results.csv");
    const std::vector<CsvRow> reference = read_rows(whole / "results.csv");
    ASSERT_EQ(reference.size(), total_rows);
    ASSERT_EQ(resumed.size(), reference.size());
    std::set<std::vector<std::string>> keys;
    for (std::size_t i = 0; i < reference.size(); ++i) {
        EXPECT_EQ(deterministic(resumed[i]), deterministic(reference[i])) << "row " << i;
        keys.insert({resumed[i].at("scene"), resumed[i].at("structure"), resumed[i].at("params"),
                     resumed[i].at("batch"), resumed[i].at("view")});
    }
    EXPECT_EQ(keys.size(), resumed.size()) << "no row twice";
    EXPECT_EQ(reference.back().at("status"), "failed");
}

}  // namespace
