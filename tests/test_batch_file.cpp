// rays/batch_file.h, ray batch files: round trip, and every way a file can be wrong is a clear
// InputError.
#include <gtest/gtest.h>
#include <zlib.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>

#include "core/error.h"
#include "rays/batch_file.h"
#include "tests/support/temp_files.h"
#include "tests/support/test_scenes.h"

using namespace lsb;
namespace fs = std::filesystem;

namespace {

struct BatchFileTest : ::testing::Test {
    lsb::testing::TempDir dir{"lsb_batch"};
    std::string path(const char* name) const { return dir.file(name); }

    RayBatch sample() const {
        RayBatch b;
        b.kind = bounce_kind(3);
        b.scene_hash = 0x1234abcd5678ef90ull;
        b.view = 2;
        b.resolution = 64;
        b.rays = lsb::testing::random_rays(9, 1000);
        b.rays[5].tfar = 2.5f;
        return b;
    }
    static void rewrite(const std::string& p, std::size_t offset, const void* bytes, std::size_t n) {
        std::fstream f(p, std::ios::in | std::ios::out | std::ios::binary);
        f.seekp(std::streamoff(offset));
        f.write(static_cast<const char*>(bytes), std::streamsize(n));
    }
    static std::string error_of(const std::string& p, std::optional<std::uint64_t> hash = std::nullopt) {
        try {
            read_batch(p, hash);
        } catch (const InputError& e) {
            return e.what();
        }
        return "";
    }
};

}  // namespace

TEST_F(BatchFileTest, RoundTripKeepsEveryBit) {
    const RayBatch b = sample();
    write_batch(path("a.rays"), b);
    const RayBatch r = read_batch(path("a.rays"), b.scene_hash);
    EXPECT_EQ(r.kind, b.kind);
    EXPECT_EQ(r.view, 2u);
    EXPECT_EQ(r.resolution, 64u);
    ASSERT_EQ(r.rays.size(), b.rays.size());
    EXPECT_EQ(std::memcmp(r.rays.data(), b.rays.data(), b.rays.size() * sizeof(Ray)), 0);
    EXPECT_EQ(fs::file_size(path("a.rays")), sizeof(BatchHeader) + 1000 * sizeof(Ray));
    // No temporary file is left behind.
    int files = 0;
    for (auto& e : fs::directory_iterator(dir.path())) files += e.is_regular_file() ? 1 : 0;
    EXPECT_EQ(files, 1);
}

TEST_F(BatchFileTest, EmptyBatchRoundTrips) {
    RayBatch b = sample();
    b.rays.clear();
    write_batch(path("e.rays"), b);
    EXPECT_TRUE(read_batch(path("e.rays")).rays.empty());
}

TEST_F(BatchFileTest, TruncatedFileIsRejected) {
    write_batch(path("t.rays"), sample());
    fs::resize_file(path("t.rays"), sizeof(BatchHeader) + 999 * sizeof(Ray) + 7);
    EXPECT_NE(error_of(path("t.rays")).find("truncated"), std::string::npos);
    fs::resize_file(path("t.rays"), 10);
    EXPECT_NE(error_of(path("t.rays")).find("truncated"), std::string::npos);
}

TEST_F(BatchFileTest, WrongMagicIsRejected) {
    write_batch(path("m.rays"), sample());
    rewrite(path("m.rays"), 0, "NOTRAYS", 7);
    EXPECT_NE(error_of(path("m.rays")).find("wrong magic"), std::string::npos);
}

TEST_F(BatchFileTest, WrongVersionIsRejected) {
    RayBatch b = sample();
    write_batch(path("v.rays"), b);
    // Rewrite the version and fix the header checksum, as a future writer would.
    BatchHeader h;
    {
        std::ifstream in(path("v.rays"), std::ios::binary);
        in.read(reinterpret_cast<char*>(&h), sizeof h);
    }
    h.version = 99;
    h.header_crc = std::uint32_t(crc32(crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(&h), offsetof(BatchHeader, header_crc)));
    rewrite(path("v.rays"), 0, &h, sizeof h);
    EXPECT_NE(error_of(path("v.rays")).find("version 99"), std::string::npos);
}

TEST_F(BatchFileTest, AbsurdCountIsRejectedWithoutAllocating) {
    write_batch(path("c.rays"), sample());
    const std::uint64_t absurd = 1ull << 60;
    rewrite(path("c.rays"), offsetof(BatchHeader, count), &absurd, sizeof absurd);
    EXPECT_FALSE(error_of(path("c.rays")).empty());  // header checksum or size check; never bad_alloc
}

TEST_F(BatchFileTest, CorruptPayloadIsRejected) {
    write_batch(path("p.rays"), sample());
    const float garbage = 1234.5f;
    rewrite(path("p.rays"), sizeof(BatchHeader) + 100 * sizeof(Ray) + 4, &garbage, sizeof garbage);
    EXPECT_NE(error_of(path("p.rays")).find("payload checksum"), std::string::npos);
}

TEST_F(BatchFileTest, ForeignSceneIsRejected) {
    write_batch(path("f.rays"), sample());
    EXPECT_NE(error_of(path("f.rays"), 42).find("another scene"), std::string::npos);
}

TEST_F(BatchFileTest, MissingFileAndUnwritableFolder) {
    EXPECT_NE(error_of(path("missing.rays")).find("cannot read"), std::string::npos);
    EXPECT_THROW(write_batch((dir / "no" / "such" / "dir" / "x.rays").string(), sample()), InputError);
}

TEST(BatchNames, RoundTrip) {
    for (BatchKind k : all_batch_kinds()) EXPECT_EQ(parse_batch_name(batch_name(k)), k);
    EXPECT_EQ(all_batch_kinds().size(), 24u);
    EXPECT_FALSE(parse_batch_name("bounce11"));
    EXPECT_FALSE(parse_batch_name("bounce0"));
    EXPECT_FALSE(parse_batch_name("diffuse0"));
    EXPECT_FALSE(parse_batch_name("diffuse11"));
    EXPECT_EQ(parse_batch_name("diffuse3"), diffuse_kind(3));
    EXPECT_EQ(batch_name(BatchKind::ao), "ao");
    EXPECT_EQ(batch_name(BatchKind::random), "random");
    EXPECT_TRUE(is_any_hit(BatchKind::ao) && is_any_hit(BatchKind::shadow) && !is_any_hit(diffuse_kind(1)));
}

TEST_F(BatchFileTest, RecordingParametersRoundTrip) {
    RayBatch b = sample();
    b.kind = BatchKind::ao;
    b.params = {3, 4, 0.1f, 77};
    write_batch(path("ao.rays"), b);
    const RayBatch r = read_batch(path("ao.rays"));
    EXPECT_EQ(r.kind, BatchKind::ao);
    EXPECT_EQ(r.params.bounces, 3u);
    EXPECT_EQ(r.params.ao_rays, 4u);
    EXPECT_EQ(r.params.ao_distance, 0.1f);
    EXPECT_EQ(r.params.seed, 77u);
}

TEST_F(BatchFileTest, VersionOneFilesStillRead) {
    // A version-1 file as lsbench wrote it: the 48-byte header without recording parameters.
    const RayBatch b = sample();
    struct V1 {
        char magic[8];
        std::uint32_t version, kind;
        std::uint64_t count, scene_hash;
        std::uint32_t view, resolution, payload_crc, header_crc;
    } h{};
    static_assert(sizeof(V1) == 48);
    std::memcpy(h.magic, "LSBRAYS", 8);
    h.version = 1;
    h.kind = std::uint32_t(b.kind);
    h.count = b.rays.size();
    h.scene_hash = b.scene_hash;
    h.view = b.view;
    h.resolution = b.resolution;
    h.payload_crc = std::uint32_t(crc32(0, reinterpret_cast<const Bytef*>(b.rays.data()), uInt(b.rays.size() * sizeof(Ray))));
    h.header_crc = std::uint32_t(crc32(0, reinterpret_cast<const Bytef*>(&h), uInt(offsetof(V1, header_crc))));
    {
        std::ofstream f(path("v1.rays"), std::ios::binary);
        f.write(reinterpret_cast<const char*>(&h), sizeof h);
        f.write(reinterpret_cast<const char*>(b.rays.data()), std::streamsize(b.rays.size() * sizeof(Ray)));
    }
    const RayBatch r = read_batch(path("v1.rays"), b.scene_hash);
    EXPECT_EQ(r.kind, b.kind);
    EXPECT_EQ(r.view, 2u);
    EXPECT_EQ(r.params.seed, 0u);
    ASSERT_EQ(r.rays.size(), b.rays.size());
    EXPECT_EQ(std::memcmp(r.rays.data(), b.rays.data(), b.rays.size() * sizeof(Ray)), 0);
    // A version-1 file cannot hold the kinds that came with version 2.
    h.kind = std::uint32_t(BatchKind::ao);
    h.header_crc = std::uint32_t(crc32(0, reinterpret_cast<const Bytef*>(&h), uInt(offsetof(V1, header_crc))));
    rewrite(path("v1.rays"), 0, &h, sizeof h);
    EXPECT_NE(error_of(path("v1.rays")).find("unknown batch kind 22"), std::string::npos);
}

TEST(BatchCoherence, SameOriginAndDirectionIsOneAndRandomRaysAreNearZero) {
    std::vector<Ray> same(64, Ray{Vec3(1, 2, 3), 0.0f, Vec3(0, 0, 1)});
    EXPECT_NEAR(batch_coherence(same), 1.0, 1e-6);
    const double random = batch_coherence(lsb::testing::random_rays(3, 4096));
    EXPECT_LT(random, 0.05);
    EXPECT_EQ(batch_coherence({}), 0.0);
    // A fan from one point: coherent origins, spread directions.
    std::vector<Ray> fan;
    for (int i = 0; i < 64; ++i) fan.push_back({Vec3(0), 0.0f, normalize(Vec3(std::cos(i * 0.3f), std::sin(i * 0.3f), 0.2f))});
    const double c = batch_coherence(fan);
    EXPECT_GT(c, random);
    EXPECT_LT(c, 1.0);
}
