// rays/pixel_file.h, the pixel files beside the batches: a round trip; every way a file can be
// wrong is a clear InputError; and the recorder gives every ray of every kind the pixel and
// segment of its path.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>

#include "core/error.h"
#include "harness/registry.h"
#include "harness/trace.h"
#include "io/scene_loader.h"
#include "rays/pixel_file.h"
#include "rays/recorder.h"
#include "tests/support/temp_files.h"
#include "tests/support/test_scenes.h"

using namespace lsb;

namespace {

struct PixelFileTest : ::testing::Test {
    lsb::testing::TempDir dir{"lsb_pixels"};

    static RayBatch sample() {
        RayBatch b;
        b.kind = BatchKind::shadow;
        b.resolution = 16;
        b.rays = lsb::testing::random_rays(3, 100);
        for (std::uint32_t i = 0; i < 100; ++i) b.pixels.push_back({(i * 7) % 256, 1 + i / 50});
        return b;
    }
    std::string written(const RayBatch& b) const {
        const std::string p = dir.file("shadow.pixels");
        write_pixels(p, b);
        return p;
    }
    static std::string error_of(const std::string& p, const RayBatch& b) {
        try {
            read_pixels(p, b);
        } catch (const InputError& e) {
            return e.what();
        }
        return "";
    }
    static void rewrite(const std::string& p, std::size_t offset, const void* bytes, std::size_t n) {
        std::fstream f(p, std::ios::in | std::ios::out | std::ios::binary);
        f.seekp(std::streamoff(offset));
        f.write(static_cast<const char*>(bytes), std::streamsize(n));
    }
};

}  // namespace

TEST_F(PixelFileTest, RoundTripsEveryEntry) {
    const RayBatch b = sample();
    const std::vector<RayPixel> back = read_pixels(written(b), b);
    ASSERT_EQ(back.size(), b.pixels.size());
    for (std::size_t i = 0; i < back.size(); ++i) {
        EXPECT_EQ(back[i].pixel, b.pixels[i].pixel);
        EXPECT_EQ(back[i].segment, b.pixels[i].segment);
    }
    EXPECT_EQ(std::filesystem::file_size(dir.file("shadow.pixels")), sizeof(PixelHeader) + 100 * sizeof(RayPixel));
    EXPECT_EQ(pixel_path("some/dir", BatchKind::shadow), "some/dir/shadow.pixels");
}

TEST_F(PixelFileTest, AnEmptyBatchRoundTrips) {  // a bounce no ray reached (under UBSan: no memcpy of nothing)
    RayBatch empty = sample();
    empty.rays.clear();
    empty.pixels.clear();
    EXPECT_TRUE(read_pixels(written(empty), empty).empty());
    EXPECT_EQ(std::filesystem::file_size(dir.file("shadow.pixels")), sizeof(PixelHeader));
}

TEST_F(PixelFileTest, RefusesAFileOfAnotherBatch) {
    RayBatch b = sample();
    const std::string p = written(b);
    RayBatch shorter = b;
    shorter.rays.pop_back();
    EXPECT_NE(error_of(p, shorter).find("belongs to another batch"), std::string::npos) << error_of(p, shorter);
    RayBatch other = b;
    other.kind = BatchKind::primary;
    EXPECT_NE(error_of(p, other).find("belongs to another batch"), std::string::npos);
    RayBatch smaller = b;
    smaller.resolution = 8;  // pixels up to 255 do not fit an 8 x 8 image
    EXPECT_NE(error_of(p, smaller).find("is outside a 8x8 image"), std::string::npos) << error_of(p, smaller);
    b.pixels.pop_back();
    EXPECT_THROW(write_pixels(p, b), InputError) << "one entry per ray, or nothing is written";
}

TEST_F(PixelFileTest, RefusesCorruptTruncatedAndForeignFiles) {
    const RayBatch b = sample();
    const std::string p = written(b);
    const std::uint32_t bad = 0xdeadbeef;
    rewrite(p, sizeof(PixelHeader) + 8, &bad, sizeof bad);
    EXPECT_NE(error_of(p, b).find("payload checksum mismatch"), std::string::npos) << error_of(p, b);
    written(b);
    rewrite(p, 16, &bad, sizeof bad);  // the count
    EXPECT_NE(error_of(p, b).find("corrupt header"), std::string::npos) << error_of(p, b);
    written(b);
    std::filesystem::resize_file(p, std::filesystem::file_size(p) - 4);
    EXPECT_NE(error_of(p, b).find("truncated or padded"), std::string::npos) << error_of(p, b);
    std::filesystem::resize_file(p, 10);
    EXPECT_NE(error_of(p, b).find("is truncated"), std::string::npos) << error_of(p, b);
    std::ofstream(p, std::ios::trunc) << std::string(64, 'x');
    EXPECT_NE(error_of(p, b).find("not an lsbench pixel file"), std::string::npos) << error_of(p, b);
    EXPECT_NE(error_of(dir.file("none.pixels"), b).find("no pixel file"), std::string::npos);
    RayBatch deep = b;
    deep.pixels[3].segment = kMaxBounces + 2;
    write_pixels(p, deep);
    EXPECT_NE(error_of(p, deep).find("entry 3"), std::string::npos) << error_of(p, deep);
}

namespace {

/// Where each ray of a recording starts: a bounce or shadow ray of segment s from pixel p starts
/// at the hit of p's ray of segment s - 1 (offset off the surface).
void expect_pixels_follow_the_paths(const Scene& scene, Workload workload) {
    auto embree = make_accel(parse_accel_spec("embree"));
    build_accel(*embree, scene, {1, 0});
    const auto trace = [&](std::span<const Ray> r, std::span<Hit> h) { trace_closest_compact(*embree, r, 1, h, nullptr); };
    RecordConfig config{24, 3, 3, 0};
    config.workload = workload;
    const std::vector<RayBatch> batches = record_workload(scene, trace, config);
    std::map<std::pair<std::uint32_t, std::uint32_t>, Vec3> origin;  // (pixel, segment) of a closest-hit ray
    for (const RayBatch& b : batches) {
        ASSERT_EQ(b.pixels.size(), b.rays.size()) << batch_name(b.kind);
        for (std::size_t i = 0; i < b.rays.size(); ++i) {
            const RayPixel px = b.pixels[i];
            ASSERT_LT(px.pixel, 24u * 24u) << batch_name(b.kind);
            if (b.kind == BatchKind::primary || b.kind == BatchKind::random) {
                EXPECT_EQ(px.pixel, i) << batch_name(b.kind) << ": one ray per pixel, in pixel order";
                EXPECT_EQ(px.segment, 0u);
            } else if (b.kind == BatchKind::ao) {
                EXPECT_EQ(px.segment, 1u);
            } else if (b.kind != BatchKind::shadow) {
                EXPECT_EQ(px.segment, std::uint32_t(std::max(bounce_of(b.kind), diffuse_of(b.kind))));
            }
            if (!is_any_hit(b.kind) && b.kind != BatchKind::random)
                origin[{px.pixel, px.segment + (diffuse_of(b.kind) ? 100u : 0u)}] = b.rays[i].org;
        }
    }
    // A mirror bounce of segment s leaves where its pixel's ray of segment s - 1 hit: the same
    // pixel had a ray one segment earlier, and each pixel has one ray per closest-hit segment.
    for (const RayBatch& b : batches) {
        if (!bounce_of(b.kind) && !diffuse_of(b.kind) && b.kind != BatchKind::shadow && b.kind != BatchKind::ao) continue;
        for (const RayPixel& px : b.pixels) {
            const std::uint32_t before = px.segment - 1 + (diffuse_of(b.kind) && px.segment > 1 ? 100u : 0u);
            EXPECT_TRUE(origin.count({px.pixel, before})) << batch_name(b.kind) << " pixel " << px.pixel
                                                          << " segment " << px.segment << " follows no ray";
        }
    }
}

}  // namespace

TEST(RecordedPixels, FollowThePathsOfThePapersWorkload) {
    expect_pixels_follow_the_paths(load_scene("sphereflake:2"), Workload::paper);
}

TEST(RecordedPixels, FollowThePathsOfTheIncoherentWorkload) {
    Scene scene = lsb::testing::mixed_scene(5);
    scene.add_default_views_and_lights();
    expect_pixels_follow_the_paths(scene, Workload::all);
}

TEST(RecordedPixels, AShadowBatchRunsSegmentBySegmentInPixelOrder) {
    auto embree = make_accel(parse_accel_spec("embree"));
    const Scene scene = load_scene("sphereflake:2");
    build_accel(*embree, scene, {1, 0});
    const auto trace = [&](std::span<const Ray> r, std::span<Hit> h) { trace_closest_compact(*embree, r, 1, h, nullptr); };
    const std::vector<RayBatch> batches = record_workload(scene, trace, {24, 3, 3, 0});
    const RayBatch& shadow = batches.back();
    ASSERT_EQ(shadow.kind, BatchKind::shadow);
    ASSERT_GT(shadow.pixels.size(), 100u);
    EXPECT_EQ(shadow.pixels.front().segment, 1u) << "shadow rays of primary hits come first";
    for (std::size_t i = 1; i < shadow.pixels.size(); ++i) {
        const RayPixel a = shadow.pixels[i - 1], b = shadow.pixels[i];
        EXPECT_TRUE(a.segment < b.segment || (a.segment == b.segment && a.pixel <= b.pixel)) << "entry " << i;
    }
}
