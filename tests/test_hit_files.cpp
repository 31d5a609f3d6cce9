// Hit files and `lsbench check` (HARNESS.md, "Hit files"): the round trip from `lsbench trace`
// of built-in structures (triangles and spheres) passes the check; a wrong answer is a mismatch
// (exit 1) naming the ray; a file that does not answer the batch, or is truncated or corrupt,
// is refused (exit 2) before anything is compared.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.h"
#include "rays/batch_file.h"
#include "rays/hit_file.h"
#include "tests/support/lsbench_process.h"

namespace fs = std::filesystem;
using lsb::testing::expect_input_error;
using lsb::testing::lsbench;

namespace {

struct HitFiles : ::testing::Test {
    static inline fs::path dir;
    static void SetUpTestSuite() {
        dir = fs::temp_directory_path() / ("lsb_hit_files_" + std::to_string(::getpid()));
        fs::create_directories(dir);
        for (const char* scene : {"bunny", "sphereflake:1"}) {
            const std::string rays = (dir / name(scene) / "rays").string();
            ASSERT_EQ(lsbench(std::string("record --scene ") + scene + " --out " + rays + " --res 24 --bounces 1").status, 0);
        }
    }
    static void TearDownTestSuite() {
        std::error_code ec;
        fs::remove_all(dir, ec);
    }
    static std::string name(const std::string& scene) { return scene == "bunny" ? "bunny" : "flake"; }
    static std::string rays(const std::string& scene) { return (dir / name(scene) / "rays").string(); }
    static lsb::testing::CliResult check(const std::string& scene, const fs::path& hits, const std::string& more = "") {
        return lsbench("check --scene " + scene + " --rays " + rays(scene) + " --hits " + hits.string() + " " + more);
    }
    /// A copy of `from`'s hit files in a new folder.
    static fs::path copy_of(const fs::path& from, const std::string& to) {
        fs::remove_all(dir / to);
        fs::copy(from, dir / to);
        return dir / to;
    }
};

TEST_F(HitFiles, TracedByBuiltInStructuresTheyPassTheCheck) {
    for (const char* scene : {"bunny", "sphereflake:1"})
        for (const char* accel : {"ntree:N=4,d=2", "linespace:N=4,d=2", "grid", "bruteforce"}) {
            SCOPED_TRACE(std::string(scene) + " " + accel);
            const fs::path hits = dir / name(scene) / (std::string("hits-") + accel);
            const auto traced = lsbench(std::string("trace --scene ") + scene + " --rays " + rays(scene) + " --accel " +
                                        accel + " --out " + hits.string());
            ASSERT_EQ(traced.status, 0) << traced.err;
            for (const char* batch : {"primary", "bounce1", "shadow"}) EXPECT_TRUE(fs::exists(hits / (std::string(batch) + ".hits")));
            const auto r = check(scene, hits);
            EXPECT_EQ(r.status, 0) << r.out << r.err;
            EXPECT_NE(r.out.find("primary: 576 rays, 0 mismatches"), std::string::npos) << r.out;
            EXPECT_NE(r.out.find("shadow:"), std::string::npos) << r.out;
        }
}

TEST_F(HitFiles, AWrongAnswerIsAMismatchNamingTheRay) {
    const fs::path good = dir / "bunny" / "hits-good";
    ASSERT_EQ(lsbench("trace --scene bunny --rays " + rays("bunny") + " --accel ntree:N=4,d=2 --out " + good.string()).status, 0);
    const lsb::RayBatch primary = lsb::read_batch(lsb::batch_path(rays("bunny"), lsb::BatchKind::primary));
    const lsb::RayBatch shadow = lsb::read_batch(lsb::batch_path(rays("bunny"), lsb::BatchKind::shadow));

    // A hit twice as near as it is.
    fs::path bad = copy_of(good, "near");
    std::vector<lsb::HitRecord> hits = lsb::read_hits(lsb::hits_path(bad.string(), lsb::BatchKind::primary), primary);
    std::size_t ray = 0;
    while (ray < hits.size() && hits[ray].prim == lsb::kHitMiss) ++ray;
    ASSERT_LT(ray, hits.size());
    hits[ray].t *= 0.5f;
    lsb::write_hits(lsb::hits_path(bad.string(), lsb::BatchKind::primary), primary, hits);
    const fs::path csv = dir / "check.csv";
    auto r = check("bunny", bad, "--batch primary --csv " + csv.string());
    EXPECT_EQ(r.status, 1) << r.out << r.err;
    EXPECT_NE(r.out.find("primary: 576 rays, 1 mismatches"), std::string::npos) << r.out;
    EXPECT_NE(r.err.find("ray " + std::to_string(ray) + ":"), std::string::npos) << r.err;
    std::ifstream rows(csv);
    std::string header, row;
    std::getline(rows, header), std::getline(rows, row);
    EXPECT_EQ(header.rfind("scene,prims,structure,params,batch,rays", 0), 0u) << header;
    EXPECT_EQ(row.rfind("bunny,", 0), 0u) << row;
    EXPECT_NE(row.find(",hits," + bad.string() + ",primary,576,"), std::string::npos) << row;
    EXPECT_NE(row.find(",mismatch,"), std::string::npos) << row;

    // The right t on the wrong primitive: one far away in the mesh's order.
    bad = copy_of(good, "wrong-prim");
    hits = lsb::read_hits(lsb::hits_path(good.string(), lsb::BatchKind::primary), primary);
    hits[ray].prim = (hits[ray].prim + 30000) % 69451;
    lsb::write_hits(lsb::hits_path(bad.string(), lsb::BatchKind::primary), primary, hits);
    r = check("bunny", bad, "--batch primary");
    EXPECT_EQ(r.status, 1) << r.out << r.err;
    EXPECT_NE(r.out.find("primary: 576 rays, 1 mismatches"), std::string::npos) << r.out;

    // An occluded shadow ray said to be visible.
    bad = copy_of(good, "visible");
    hits = lsb::read_hits(lsb::hits_path(bad.string(), lsb::BatchKind::shadow), shadow);
    ray = 0;
    while (ray < hits.size() && hits[ray].prim == lsb::kHitMiss) ++ray;
    ASSERT_LT(ray, hits.size());
    hits[ray] = {};
    lsb::write_hits(lsb::hits_path(bad.string(), lsb::BatchKind::shadow), shadow, hits);
    r = check("bunny", bad, "--batch shadow");
    EXPECT_EQ(r.status, 1) << r.out << r.err;
    EXPECT_NE(r.err.find("shadow ray " + std::to_string(ray) + ": occluded 0, embree 1"), std::string::npos) << r.err;
}

// Every mismatch line names the batch it checks: an ao batch's, "ao", not "shadow" (issue 35).
TEST_F(HitFiles, AMismatchInAnAoBatchNamesTheAoBatch) {
    const std::string rays = (dir / "bunny-ao" / "rays").string();
    ASSERT_EQ(lsbench("record --scene bunny --out " + rays + " --res 16 --workload diffuse --diffuse-bounces 1").status, 0);
    const fs::path good = dir / "bunny-ao" / "hits-good";
    ASSERT_EQ(lsbench("trace --scene bunny --rays " + rays + " --accel ntree:N=4,d=2 --out " + good.string()).status, 0);
    const lsb::RayBatch ao = lsb::read_batch(lsb::batch_path(rays, lsb::BatchKind::ao));
    const fs::path bad = copy_of(good, "ao-visible");
    std::vector<lsb::HitRecord> hits = lsb::read_hits(lsb::hits_path(bad.string(), lsb::BatchKind::ao), ao);
    std::size_t ray = 0;
    while (ray < hits.size() && hits[ray].prim == lsb::kHitMiss) ++ray;
    ASSERT_LT(ray, hits.size());
    hits[ray] = {};  // an occluded ao ray said to be visible
    lsb::write_hits(lsb::hits_path(bad.string(), lsb::BatchKind::ao), ao, hits);
    const auto r = lsbench("check --scene bunny --rays " + rays + " --hits " + bad.string() + " --batch ao");
    EXPECT_EQ(r.status, 1) << r.out << r.err;
    EXPECT_NE(r.err.find("mismatch " + bad.string() + " ao ray " + std::to_string(ray) + ": occluded 0, embree 1"),
              std::string::npos)
        << r.err;
    EXPECT_EQ(r.err.find("shadow"), std::string::npos) << r.err;
}

TEST_F(HitFiles, AFileThatDoesNotAnswerTheBatchIsRefused) {
    const fs::path good = dir / "flake" / "hits-good";
    ASSERT_EQ(lsbench("trace --scene sphereflake:1 --rays " + rays("sphereflake:1") + " --accel grid --out " + good.string()).status, 0);
    const std::string primary = "primary.hits";

    fs::path bad = copy_of(good, "other-kind");
    fs::copy_file(good / "shadow.hits", bad / primary, fs::copy_options::overwrite_existing);
    expect_input_error(check("sphereflake:1", bad), "answers batch shadow, not primary");

    bad = copy_of(good, "other-rays");  // answers to the bunny's rays: another scene
    const fs::path bunny = dir / "bunny" / "hits-for-flake";
    ASSERT_EQ(lsbench("trace --scene bunny --rays " + rays("bunny") + " --accel grid --batch primary --out " + bunny.string()).status, 0);
    fs::copy_file(bunny / primary, bad / primary, fs::copy_options::overwrite_existing);
    expect_input_error(check("sphereflake:1", bad, "--batch primary"), "does not answer this batch");

    // The same scene and kind, other rays (another resolution): the ray checksum tells.
    const fs::path other = dir / "flake" / "rays-32";
    ASSERT_EQ(lsbench("record --scene sphereflake:1 --out " + other.string() + " --res 32 --bounces 1").status, 0);
    const lsb::RayBatch ours = lsb::read_batch(lsb::batch_path(rays("sphereflake:1"), lsb::BatchKind::primary));
    lsb::RayBatch theirs = lsb::read_batch(lsb::batch_path(other.string(), lsb::BatchKind::primary));
    theirs.rays.resize(ours.rays.size());  // as many rays, so that only the checksum differs
    lsb::write_hits((bad / primary).string(), theirs, std::vector<lsb::HitRecord>(theirs.rays.size()));
    expect_input_error(check("sphereflake:1", bad, "--batch primary"), "answers other rays");

    bad = copy_of(good, "truncated");
    fs::resize_file(bad / primary, fs::file_size(bad / primary) - 8);
    expect_input_error(check("sphereflake:1", bad), "truncated or padded");

    bad = copy_of(good, "corrupt");
    {
        std::fstream f(bad / primary, std::ios::in | std::ios::out | std::ios::binary);
        f.seekp(60);
        f.put('\x7f');
    }
    expect_input_error(check("sphereflake:1", bad), "corrupt");

    bad = copy_of(good, "missing");
    fs::remove(bad / "bounce1.hits");
    expect_input_error(check("sphereflake:1", bad), "no hit file");

    expect_input_error(lsbench("trace --scene sphereflake:1 --rays " + rays("sphereflake:1") +
                               " --accel linespace:N=4,d=2,approx=1 --batch shadow --out " + (dir / "approx").string()),
                       "exact answers only");
}

TEST(HitFile, WritesOnlyOneAnswerPerRay) {
    lsb::RayBatch batch;
    batch.rays.resize(3);
    EXPECT_THROW(lsb::write_hits((fs::temp_directory_path() / "lsb_never.hits").string(), batch, {{}, {}}), lsb::InputError);
}

}  // namespace
