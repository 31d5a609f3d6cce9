// The exactness rule against Embree: matches, ties and mismatches are told apart correctly.
#include <gtest/gtest.h>

#include "harness/exactness.h"

using namespace lsb;

namespace {
Scene two_triangles() {
    Scene s;
    s.name = "two";
    s.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0, 0, 1}, {1, 0, 1}, {0, 1, 1}};
    s.indices = {0, 1, 2, 1, 3, 2, 4, 5, 6};
    s.spheres.push_back({{5, 5, 5}, 1.0f});
    s.finalize();
    return s;
}
const Ray kDown{{0.25f, 0.25f, 2}, 0, {0, 0, -1}, 1e30f};
}  // namespace

TEST(Exactness, SamePrimitiveWithinToleranceMatches) {
    const Scene s = two_triangles();
    const auto rule = ExactnessRule::for_scene(s);
    EXPECT_EQ(compare_closest(s, rule, kDown, {1.0f, 2}, {1.0f, 2}), Verdict::match);
    EXPECT_EQ(compare_closest(s, rule, kDown, {1.0f, 2}, {1.0f + 1e-6f, 2}), Verdict::match);
    EXPECT_EQ(compare_closest(s, rule, kDown, {}, {}), Verdict::match);
}

TEST(Exactness, WrongPrimitiveOrMissIsAMismatch) {
    const Scene s = two_triangles();
    const auto rule = ExactnessRule::for_scene(s);
    EXPECT_EQ(compare_closest(s, rule, kDown, {2.0f, 0}, {1.0f, 2}), Verdict::mismatch);  // missed the nearer one
    EXPECT_EQ(compare_closest(s, rule, kDown, {}, {1.0f, 2}), Verdict::mismatch);
    EXPECT_EQ(compare_closest(s, rule, kDown, {1.0f, 2}, {}), Verdict::mismatch);
    EXPECT_EQ(compare_closest(s, rule, kDown, {1.0f, 2}, {1.5f, 2}), Verdict::mismatch);  // wrong t
}

TEST(Exactness, CoincidentHitsOnAnotherPrimitiveAreTies) {
    const Scene s = two_triangles();
    const auto rule = ExactnessRule::for_scene(s);
    EXPECT_EQ(compare_closest(s, rule, kDown, {2.0f, 0}, {2.0f, 1}), Verdict::tie);
}

TEST(Exactness, AnotherPrimitiveAtTheRightDistanceIsATieOnlyWhereItLies) {
    const Scene s = two_triangles();
    const auto rule = ExactnessRule::for_scene(s);
    // At (0.25, 0.25, 0) lies triangle 0 only: naming triangle 1 there, at the right t, is wrong.
    EXPECT_EQ(compare_closest(s, rule, kDown, {2.0f, 1}, {2.0f, 0}), Verdict::mismatch);
    EXPECT_EQ(compare_closest(s, rule, kDown, {2.0f, 3}, {2.0f, 0}), Verdict::mismatch);   // the sphere, far away
    EXPECT_EQ(compare_closest(s, rule, kDown, {2.0f, 99}, {2.0f, 0}), Verdict::mismatch);  // no such primitive
    EXPECT_TRUE(lies_on(s, rule, kDown, 0, 2.0f));
    EXPECT_FALSE(lies_on(s, rule, kDown, 1, 2.0f));
    const Ray up{{5.0f, 5.0f, 0}, 0, {0, 0, 1}, 1e30f};  // meets the sphere at z = 4
    EXPECT_TRUE(lies_on(s, rule, up, 3, 4.0f));
    EXPECT_FALSE(lies_on(s, rule, up, 3, 4.5f));
}

TEST(Exactness, GrazingTheSharedEdgeIsATie) {
    const Scene s = two_triangles();
    const auto rule = ExactnessRule::for_scene(s);
    const Ray on_edge{{0.5f, 0.5f, 2}, 0, {0, 0, -1}, 1e30f};  // on the diagonal shared by 0 and 1
    EXPECT_EQ(compare_closest(s, rule, on_edge, {}, {2.0f, 0}), Verdict::tie);
    const Ray silhouette{{6.0f, 5.0f, 0}, 0, {0, 0, 1}, 1e30f};  // touches the sphere's silhouette
    EXPECT_EQ(compare_closest(s, rule, silhouette, {5.0f, 3}, {}), Verdict::tie);
    const Ray through{{5.0f, 5.0f, 0}, 0, {0, 0, 1}, 1e30f};
    EXPECT_EQ(compare_closest(s, rule, through, {4.0f, 3}, {}), Verdict::mismatch);
}

TEST(Exactness, OcclusionDisagreements) {
    const Scene s = two_triangles();
    const auto rule = ExactnessRule::for_scene(s);
    const Ray shadow{{0.25f, 0.25f, 2}, 0, {0, 0, -1}, 1.5f};
    EXPECT_EQ(compare_occluded(s, rule, shadow, true, true, {}), Verdict::match);
    EXPECT_EQ(compare_occluded(s, rule, shadow, true, false, {1.0f, 2}), Verdict::mismatch);
    const Ray to_light{{0.25f, 0.25f, 2}, 0, {0, 0, -1}, 1.0f};  // the occluder sits at tfar
    EXPECT_EQ(compare_occluded(s, rule, to_light, true, false, {1.0f, 2}), Verdict::tie);
}

TEST(Exactness, AnAnswerOutsideTheIntervalIsAMismatch) {
    // A hit file may name a t outside [tnear, tfar]: that is no graze of the segment's ends.
    const Scene s = two_triangles();
    const auto rule = ExactnessRule::for_scene(s);
    const Ray short_ray{{0.25f, 0.25f, 2}, 0, {0, 0, -1}, 0.9f};  // ends before triangle 2 (t = 1)
    EXPECT_EQ(compare_closest(s, rule, short_ray, {1.0f, 2}, {}), Verdict::mismatch);
    EXPECT_EQ(compare_occluded(s, rule, short_ray, true, false, {1.0f, 2}), Verdict::mismatch);
    const Ray late_ray{{0.25f, 0.25f, 2}, 1.1f, {0, 0, -1}, 1e30f};  // starts past triangle 2
    EXPECT_EQ(compare_closest(s, rule, late_ray, {1.0f, 2}, {2.0f, 0}), Verdict::mismatch);
    EXPECT_EQ(compare_closest(s, rule, late_ray, {}, {2.0f, 0}), Verdict::mismatch);
    const Ray just_short{{0.25f, 0.25f, 2}, 0, {0, 0, -1}, 1.0f - 1e-7f};  // within the tolerance
    EXPECT_EQ(compare_closest(s, rule, just_short, {1.0f, 2}, {}), Verdict::tie);
}
