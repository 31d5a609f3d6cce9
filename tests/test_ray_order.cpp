// Ray order as an experiment ('lsbench bench --order sorted'): the sorted order is a stable
// permutation by direction octant, then by the Morton code of the origin; every structure gives
// the same per-ray answers in either order (answers are mapped back to batch order); a bad
// order is a one-line input error; the CSV's order column says which was traced.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "core/error.h"
#include "harness/batch_set.h"
#include "harness/ray_order.h"
#include "harness/registry.h"
#include "harness/trace.h"
#include "io/scene_loader.h"
#include "rays/recorder.h"
#include "tests/support/bit_exact.h"
#include "tests/support/lsbench_process.h"
#include "tests/support/results_rows.h"
#include "tests/support/temp_files.h"
#include "tests/support/test_scenes.h"

using namespace lsb;
using namespace lsb::testing;

namespace {

const Aabb kBox{Vec3(0.0f), Vec3(1.0f)};

Ray ray_at(Vec3 org, Vec3 dir) { return Ray{org, 0.0f, dir, 1e30f}; }

}  // namespace

TEST(RayOrder, MortonCodeInterleavesTenBitsPerAxisAndClamps) {
    EXPECT_EQ(morton_code(Vec3(0.0f), kBox), 0u);
    EXPECT_EQ(morton_code(Vec3(1.0f), kBox), (1u << 30) - 1) << "the far corner is the last cell";
    EXPECT_EQ(morton_code(Vec3(5.0f, -3.0f, 1.0f), kBox), morton_code(Vec3(1.0f, 0.0f, 1.0f), kBox));
    const float cell = 1.0f / 1024.0f;
    EXPECT_EQ(morton_code(Vec3(1.5f * cell, 0.0f, 0.0f), kBox), 1u);  // x in the lowest bit
    EXPECT_EQ(morton_code(Vec3(0.0f, 1.5f * cell, 0.0f), kBox), 2u);
    EXPECT_EQ(morton_code(Vec3(0.0f, 0.0f, 1.5f * cell), kBox), 4u);
    EXPECT_EQ(morton_code(Vec3(2.5f * cell, 0.0f, 0.0f), kBox), 8u);
    const Aabb flat{Vec3(0.0f), Vec3(1.0f, 1.0f, 0.0f)};
    EXPECT_EQ(morton_code(Vec3(0.0f, 0.0f, 0.0f), flat), 0u) << "a flat axis is cell 0";
}

TEST(RayOrder, SortedIsAStablePermutationByOctantThenOrigin) {
    TraceableRays rays;
    const std::vector<Ray> input = {
        ray_at(Vec3(0.9f), Vec3(1, 1, -1)),  ray_at(Vec3(0.1f), Vec3(1, 1, 1)),   ray_at(Vec3(0.9f), Vec3(1, 1, 1)),
        ray_at(Vec3(0.1f), Vec3(-1, 1, 1)), ray_at(Vec3(0.1f), Vec3(1, 1, 1)),   ray_at(Vec3(0.5f), Vec3(1, 1, -1)),
    };
    for (std::size_t i = 0; i < input.size(); ++i) {
        rays.rays.push_back(input[i]);
        rays.index.push_back(std::uint32_t(10 + 2 * i));  // batch positions, as if some were untraceable
    }
    rays.total = 30;
    const TraceableRays sorted = sorted_by_octant_and_origin(rays, kBox);
    ASSERT_EQ(sorted.rays.size(), input.size());
    EXPECT_EQ(sorted.total, 30u);
    // Octant 0 (+,+,+) by origin, the two equal keys in recorded order; then octant 1 (-x);
    // then octant 4 (-z) by origin.
    const std::vector<std::uint32_t> want = {12, 18, 14, 16, 20, 10};
    EXPECT_EQ(sorted.index, want);
    for (std::size_t i = 0; i < sorted.rays.size(); ++i) {
        const std::size_t from = (sorted.index[i] - 10) / 2;
        EXPECT_EQ(sorted.rays[i].org.x, input[from].org.x) << "each ray keeps its batch index";
        EXPECT_EQ(sorted.rays[i].dir.z, input[from].dir.z);
        if (i > 0) {
            EXPECT_LE(ray_order_key(sorted.rays[i - 1], kBox), ray_order_key(sorted.rays[i], kBox));
        }
    }
}

TEST(RayOrder, ParsesRecordedAndSortedOnly) {
    EXPECT_EQ(parse_ray_order("recorded"), RayOrder::recorded);
    EXPECT_EQ(parse_ray_order("sorted"), RayOrder::sorted);
    EXPECT_THROW(parse_ray_order("random"), InputError);
    EXPECT_EQ(ray_order_name(RayOrder::sorted), "sorted");
}

namespace {

void expect_same_answers_in_both_orders(const Scene& scene, const std::string& scene_name) {
    auto reference = make_accel(parse_accel_spec("embree"));
    build_accel(*reference, scene, {2, 0});
    const auto trace = [&](std::span<const Ray> r, std::span<Hit> h) {
        trace_closest_compact(*reference, r, 2, h, nullptr);
    };
    const std::vector<RayBatch> batches = record_workload(scene, trace, {32, 2, 3, 0});
    const std::vector<std::string> specs = {"bruteforce",      "grid",           "octree:depth=4,leaf=4",
                                            "ntree:N=4,d=2,leaf=8", "linespace:N=4,d=2,leaf=8",
                                            "linespace:N=4,d=2,leaf=8,mode=table", "embree",
                                            "embree:mode=packet4", "embree:mode=stream"};
    for (const std::string& spec : specs) {
        auto accel = make_accel(parse_accel_spec(spec));
        build_accel(*accel, scene, {2, 0});
        for (const RayBatch& b : batches) {
            LoadedBatch loaded{b, select_traceable(b.rays)};
            const auto answers = [&] {
                Answers out;
                trace_closest(*accel, loaded.traceable, 2, out.hits, nullptr, coherence_of(b.kind));
                trace_occluded(*accel, loaded.traceable, 2, out.occluded, nullptr, coherence_of(b.kind));
                return out;
            };
            const Answers recorded = answers();
            put_in_order(loaded, RayOrder::sorted, scene.bounds);
            ASSERT_EQ(loaded.order, RayOrder::sorted);
            const Answers sorted = answers();
            EXPECT_EQ(expect_bit_exact(recorded, sorted, b.rays, scene_name + " " + spec + " " + batch_name(b.kind)), 0);
            if (b.kind == BatchKind::primary) {
                EXPECT_GT(hit_count(recorded), 100) << spec;
            }
            put_in_order(loaded, RayOrder::recorded, scene.bounds);
            EXPECT_EQ(loaded.traceable.index, select_traceable(b.rays).index) << "back to the recorded order";
        }
    }
}

}  // namespace

TEST(RayOrder, EveryStructureAnswersTheSameInBothOrdersOnSpheres) {
    expect_same_answers_in_both_orders(load_scene("sphereflake:2"), "sphereflake:2");
}

TEST(RayOrder, EveryStructureAnswersTheSameInBothOrdersOnTrianglesAndSpheres) {
    Scene scene = mixed_scene(7);  // a triangle soup, small spheres and a big one
    scene.add_default_views_and_lights();
    expect_same_answers_in_both_orders(scene, "mixed scene");
}

struct RayOrderCli : ::testing::Test {
    static inline std::unique_ptr<TempDir> temp;
    static void SetUpTestSuite() {
        temp = std::make_unique<TempDir>("lsb_ray_order");
        const CliResult r = lsbench("record --scene sphereflake:1 --out " + rays() + " --res 16 --bounces 1");
        ASSERT_EQ(r.status, 0) << r.err;
    }
    static void TearDownTestSuite() { temp.reset(); }
    static std::string rays() { return temp->file("sf1"); }
    static std::string bench(const std::string& order, const std::string& csv) {
        return "bench --scene sphereflake:1 --rays " + rays() +
               " --accel grid --repetitions 1 --min-time 0.01 --threads 1 --batch primary --csv " + csv + order;
    }
};

TEST_F(RayOrderCli, ABadOrderIsOneLineExitTwo) {
    const std::string csv = temp->file("bad.csv");
    expect_input_error(lsbench(bench(" --order shuffled", csv)),
                       "--order 'shuffled' is not accepted (accepted: recorded, sorted)");
    EXPECT_FALSE(std::filesystem::exists(csv)) << "refused before any row";
}

TEST_F(RayOrderCli, TheOrderColumnSaysWhichOrderWasTraced) {
    const std::string csv = temp->file("order.csv");
    const CliResult recorded = lsbench(bench("", csv));
    ASSERT_EQ(recorded.status, 0) << recorded.err;
    const CliResult sorted = lsbench(bench(" --order sorted", csv));
    ASSERT_EQ(sorted.status, 0) << sorted.err;
    const std::vector<CsvRow> rows = read_rows(csv);
    ASSERT_EQ(rows.size(), 2u);
    EXPECT_EQ(rows[0].at("order"), "recorded");
    EXPECT_EQ(rows[1].at("order"), "sorted");
    EXPECT_EQ(rows[0].at("node_visits_per_ray"), rows[1].at("node_visits_per_ray"))
        << "counters are sums over the same rays";
}
