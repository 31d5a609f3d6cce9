// Ray order as an experiment ('lsbench bench --order'): the sorted order is a stable
// permutation by direction octant, then by the Morton code of the origin; the tiled order one by
// segment, 8x8 pixel tile and Morton code inside the tile; every structure gives the same
// per-ray answers in every order (answers are mapped back to batch order); a bad order, or a
// tiled order without pixel files, is a one-line input error; the order column says which.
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

TEST(RayOrder, ParsesRecordedSortedAndTile8Only) {
    EXPECT_EQ(parse_ray_order("recorded"), RayOrder::recorded);
    EXPECT_EQ(parse_ray_order("sorted"), RayOrder::sorted);
    EXPECT_EQ(parse_ray_order("tile8"), RayOrder::tile8);
    EXPECT_THROW(parse_ray_order("random"), InputError);
    EXPECT_THROW(parse_ray_order("tile4"), InputError);
    EXPECT_EQ(ray_order_name(RayOrder::sorted), "sorted");
    EXPECT_EQ(ray_order_name(RayOrder::tile8), "tile8");
    EXPECT_EQ(ray_order_name(RayOrder::recorded), "recorded");
}

TEST(RayOrder, Tile8WalksTilesRowByRowAndMortonInsideEachTile) {
    constexpr std::uint32_t res = 20;  // 3 x 3 tiles, the last row and column of tiles cut to 4 pixels
    std::vector<RayPixel> pixels;
    TraceableRays rays;
    for (std::uint32_t p = 0; p < res * res; ++p) {
        pixels.push_back({p, 0});
        rays.rays.push_back(ray_at(Vec3(float(p)), Vec3(1.0f, 0.0f, 0.0f)));
        rays.index.push_back(p);
    }
    rays.total = rays.rays.size();
    const TraceableRays tiled = tiled_by_pixel(rays, pixels, res);
    ASSERT_EQ(tiled.index.size(), res * res);
    const auto pixel = [&](std::size_t k) { return std::pair(tiled.index[k] % res, tiled.index[k] / res); };
    // Tile (0, 0) first, in Morton order: (0,0) (1,0) (0,1) (1,1) (2,0) (3,0) (2,1) (3,1) (0,2) ...
    const std::vector<std::pair<std::uint32_t, std::uint32_t>> first = {{0, 0}, {1, 0}, {0, 1}, {1, 1}, {2, 0},
                                                                         {3, 0}, {2, 1}, {3, 1}, {0, 2}};
    for (std::size_t k = 0; k < first.size(); ++k) EXPECT_EQ(pixel(k), first[k]) << "position " << k;
    EXPECT_EQ(pixel(63), std::pair(7u, 7u)) << "a tile's last pixel is its far corner";
    EXPECT_EQ(pixel(64), std::pair(8u, 0u)) << "then the next tile of the row";
    EXPECT_EQ(pixel(2 * 64 + 0), std::pair(16u, 0u)) << "the cut tile at the row's end";
    EXPECT_EQ(pixel(2 * 64 + 32), std::pair(0u, 8u)) << "a cut tile holds 4 x 8 pixels, then the next row of tiles";
    for (std::size_t k = 0; k < tiled.index.size(); ++k)
        EXPECT_EQ(tiled.rays[k].org.x, float(tiled.index[k])) << "each ray keeps its batch index";
    std::vector<std::uint32_t> all = tiled.index;
    std::sort(all.begin(), all.end());
    for (std::uint32_t p = 0; p < res * res; ++p) ASSERT_EQ(all[p], p) << "a permutation";
}

TEST(RayOrder, Tile8KeepsSegmentsApartAndAPixelsRaysInTheirOrder) {
    // A shadow batch: segment 1 (from primary hits) after segment 2 in the file would be wrong;
    // here pixel 9's two rays of segment 1, then pixel 0 of segment 2, then pixel 1 of segment 1.
    const std::vector<RayPixel> pixels = {{9, 1}, {9, 1}, {0, 2}, {1, 1}, {0, 1}};
    TraceableRays rays;
    for (std::uint32_t i = 0; i < pixels.size(); ++i) {
        rays.rays.push_back(ray_at(Vec3(float(i)), Vec3(0.0f, 0.0f, 1.0f)));
        rays.index.push_back(i);
    }
    rays.total = rays.rays.size();
    EXPECT_EQ(tiled_by_pixel(rays, pixels, 16).index, (std::vector<std::uint32_t>{4, 3, 0, 1, 2}));
    EXPECT_LT(tile8_key({63, 1}, 64), tile8_key({0, 2}, 64)) << "segment first";
    EXPECT_THROW(tiled_by_pixel(rays, pixels, 0), InputError);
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
                                            "embree:mode=packet4", "embree:mode=stream",
                                            "ntree:N=4,d=2,leaf=8,packet=8", "linespace:N=4,d=2,leaf=8,packet=8"};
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
            for (RayOrder order : {RayOrder::sorted, RayOrder::tile8}) {
                put_in_order(loaded, order, scene.bounds);
                ASSERT_EQ(loaded.order, order);
                if (loaded.traceable.rays.size() > 64) {
                    EXPECT_NE(loaded.traceable.index, select_traceable(b.rays).index) << "another order";
                }
                const Answers other = answers();
                EXPECT_EQ(expect_bit_exact(recorded, other, b.rays,
                                           scene_name + " " + spec + " " + batch_name(b.kind) + " " + ray_order_name(order)),
                          0);
            }
            if (b.kind == BatchKind::primary) {
                EXPECT_GT(hit_count(recorded), 100) << spec;
            }
            put_in_order(loaded, RayOrder::recorded, scene.bounds);
            EXPECT_EQ(loaded.traceable.index, select_traceable(b.rays).index) << "back to the recorded order";
        }
    }
}

}  // namespace

TEST(RayOrder, EveryStructureAnswersTheSameInEveryOrderOnSpheres) {
    expect_same_answers_in_both_orders(load_scene("sphereflake:2"), "sphereflake:2");
}

TEST(RayOrder, EveryStructureAnswersTheSameInEveryOrderOnTrianglesAndSpheres) {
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
                       "--order 'shuffled' is not accepted (accepted: recorded, sorted, tile8)");
    EXPECT_FALSE(std::filesystem::exists(csv)) << "refused before any row";
}

TEST_F(RayOrderCli, TheOrderColumnSaysWhichOrderWasTraced) {
    const std::string csv = temp->file("order.csv");
    const CliResult recorded = lsbench(bench("", csv));
    ASSERT_EQ(recorded.status, 0) << recorded.err;
    const CliResult sorted = lsbench(bench(" --order sorted", csv));
    ASSERT_EQ(sorted.status, 0) << sorted.err;
    const CliResult tiled = lsbench(bench(" --order tile8", csv));
    ASSERT_EQ(tiled.status, 0) << tiled.err;
    const std::vector<CsvRow> rows = read_rows(csv);
    ASSERT_EQ(rows.size(), 3u);
    EXPECT_EQ(rows[0].at("order"), "recorded");
    EXPECT_EQ(rows[1].at("order"), "sorted");
    EXPECT_EQ(rows[2].at("order"), "tile8");
    EXPECT_EQ(rows[0].at("node_visits_per_ray"), rows[1].at("node_visits_per_ray"))
        << "counters are sums over the same rays";
    EXPECT_EQ(rows[0].at("node_visits_per_ray"), rows[2].at("node_visits_per_ray"));
}

TEST_F(RayOrderCli, TheTiledOrderWithoutPixelFilesSaysToRecordAgain) {
    const std::string old = temp->file("no_pixels");
    std::filesystem::create_directories(old);
    std::filesystem::copy_file(rays() + "/primary.rays", old + "/primary.rays");
    const std::string csv = temp->file("tile8.csv");
    const CliResult r = lsbench("bench --scene sphereflake:1 --rays " + old +
                                " --accel grid --repetitions 1 --min-time 0.01 --threads 1 --order tile8 --csv " + csv);
    expect_input_error(r, "--order tile8 needs the pixel of every ray of batch primary, and its folder has no "
                          "primary.pixels: record it again with this lsbench ('lsbench record')");
    const CliResult recorded = lsbench("bench --scene sphereflake:1 --rays " + old +
                                       " --accel grid --repetitions 1 --min-time 0.01 --threads 1 --csv " + csv);
    EXPECT_EQ(recorded.status, 0) << "every other order needs no pixel file: " << recorded.err;
}
