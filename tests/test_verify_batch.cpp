// harness/verify_batch.h, the check that verify and sweep share: a correct structure's batch has
// no mismatch against the reference, a wrong answer is counted as one (closest hit and occlusion),
// the tally's text and row columns say so, and an approximate structure is refused closest-hit
// batches.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "baselines/bruteforce_accel.h"
#include "baselines/embree_accel.h"
#include "core/error.h"
#include "harness/exactness.h"
#include "harness/registry.h"
#include "harness/trace.h"
#include "harness/verify_batch.h"
#include "tests/support/test_scenes.h"

namespace lsb {
namespace {

using namespace lsb::testing;

struct Fixture {
    Scene scene = finalized(mixed_scene(4), "mixed");
    std::unique_ptr<Accel> embree = make_embree_accel(), brute = make_bruteforce_accel();
    RayBatch batch;
    TraceableRays rays;
    ExactnessRule rule = ExactnessRule::for_scene(scene);
    explicit Fixture(BatchKind kind) {
        embree->build(scene, {});
        brute->build(scene, {});
        batch.kind = kind;
        batch.rays = aimed_rays(scene, 5, 600);
        rays = select_traceable(batch.rays);
    }
};

TEST(VerifyBatch, ACorrectStructureHasNoMismatchAndAWrongAnswerIsOne) {
    Fixture f(BatchKind::primary);
    const ReferenceAnswers ref = trace_reference(*f.embree, f.batch, f.rays, 1);
    ASSERT_EQ(ref.hits.size(), f.rays.rays.size());
    TraceCounters counters;
    const Tally ok = verify_batch(f.scene, f.rule, f.batch, f.rays, *f.brute, *f.embree, ref, 1, counters, "brute");
    EXPECT_EQ(ok.mismatches, 0u);
    EXPECT_GT(counters.prim_tests, 0u) << "the counting pass sums into the counters";
    std::vector<Hit> ours = ref.hits;
    std::size_t wrong = 0;
    while (wrong < ours.size() && !ours[wrong].found()) ++wrong;
    ASSERT_LT(wrong, ours.size());
    ours[wrong] = Hit{};  // a hit missed
    const Tally bad = compare_closest_batch(f.scene, f.rule, f.batch, ours, ref.hits, "broken");
    EXPECT_EQ(bad.mismatches, 1u);
    EXPECT_EQ(tally_text(bad, ours.size()), "1 mismatches, 0 ties");
    ResultRow row;
    set_tally(row, bad);
    EXPECT_EQ(row.status, "mismatch");
    EXPECT_EQ(row.mismatches, 1u);
    set_tally(row, ok);
    EXPECT_EQ(row.status, "ok");
}

TEST(VerifyBatch, OcclusionAnswersAreComparedToo) {
    Fixture f(BatchKind::shadow);
    const ReferenceAnswers ref = trace_reference(*f.embree, f.batch, f.rays, 1);
    ASSERT_EQ(ref.occluded.size(), f.rays.rays.size());
    TraceCounters counters;
    EXPECT_EQ(verify_batch(f.scene, f.rule, f.batch, f.rays, *f.brute, *f.embree, ref, 1, counters, "brute").mismatches,
              0u);
    std::vector<std::uint8_t> ours = ref.occluded;
    std::size_t flipped = 0;
    while (flipped < ours.size() && !ours[flipped]) ++flipped;
    ASSERT_LT(flipped, ours.size());
    ours[flipped] = 0;  // an occluder missed
    const Tally bad = compare_occluded_batch(f.scene, f.rule, f.batch, ours, ref.occluded,
                                             [](std::size_t) { return Hit{}; }, *f.embree, "broken");
    EXPECT_EQ(bad.mismatches, 1u);
}

TEST(VerifyBatch, AnApproximateStructureIsRefusedClosestHitAndTalliedByItsErrors) {
    auto approx = make_accel(parse_accel_spec("linespace:N=4,d=3,approx=1"));
    EXPECT_THROW(check_answerable(*approx, "approx", BatchKind::primary), InputError);
    EXPECT_NO_THROW(check_answerable(*approx, "approx", BatchKind::shadow));
    EXPECT_NO_THROW(check_answerable(*make_bruteforce_accel(), "brute", BatchKind::primary));
    Tally t;
    t.approximate = true, t.false_occlusions = 3, t.false_visibilities = 0;
    EXPECT_EQ(tally_text(t, 600), "approximate: 3 false occlusions (0.50 %), 0 false visibilities (0.00 %)");
    ResultRow row;
    set_tally(row, t);
    EXPECT_EQ(row.status, "ok");
    EXPECT_FALSE(row.mismatches);
    EXPECT_EQ(row.false_occlusions, 3u);
}

}  // namespace
}  // namespace lsb
