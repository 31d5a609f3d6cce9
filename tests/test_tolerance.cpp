// The exactness rule's tolerance (HARNESS.md, "Exactness"): absolute plus a few float ulps of
// the magnitudes involved, the segment's distance to an edge for grazing, both ends of the
// segment. Verdicts on whole far-camera batches: test_far_rays.cpp.
#include <gtest/gtest.h>

#include <cmath>

#include "harness/exactness.h"

using namespace lsb;

namespace {

Scene unit_square() {
    Scene s;
    s.name = "square";
    s.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
    s.indices = {0, 1, 2, 1, 3, 2};
    s.finalize();
    return s;
}

TEST(Tolerance, IsAFewUlpsOfTheMagnitudesInvolved) {
    const Scene s = unit_square();
    const ExactnessRule rule = ExactnessRule::for_scene(s);
    EXPECT_DOUBLE_EQ(rule.absolute, double(1e-5f) * std::sqrt(2.0));  // of the diagonal
    EXPECT_DOUBLE_EQ(rule.magnitude, std::sqrt(2.0));                 // the diagonal > 1
    const Ray near{{0.25f, 0.25f, 1}, 0, {0, 0, -1}};
    const Ray far{{0.25f, 0.25f, 1e4f}, 0, {0, 0, -1}};
    const double ulp = kToleranceUlps * 0x1p-23;
    EXPECT_DOUBLE_EQ(rule.at(near, 1.0f), rule.absolute + ulp * (1.0 + 1.0 + rule.magnitude));
    EXPECT_DOUBLE_EQ(rule.at(far, 1e4f), rule.absolute + ulp * (1e4 + 1e4 + rule.magnitude));
    // Unnormalised directions: t is in units of |dir|.
    const Ray scaled{{0.25f, 0.25f, 1e4f}, 0, {0, 0, -4}};
    EXPECT_DOUBLE_EQ(rule.at(scaled, 2.5e3f), rule.at(far, 1e4f));
}

TEST(Tolerance, TheSamePrimitiveTwoUlpsApartMatchesFarAwayButNotAWrongT) {
    const Scene s = unit_square();
    const ExactnessRule rule = ExactnessRule::for_scene(s);
    const Ray far{{0.25f, 0.25f, 1e4f}, 0, {0, 0, -1}};
    const float t = 1e4f, two_ulps = std::nextafter(std::nextafter(t, 2e4f), 2e4f);
    EXPECT_EQ(compare_closest(s, rule, far, {t, 0}, {two_ulps, 0}), Verdict::match);
    // Near the scene the same two ulps of 1e4 are far beyond the tolerance.
    const Ray near{{0.25f, 0.25f, 1}, 0, {0, 0, -1}};
    EXPECT_EQ(compare_closest(s, rule, near, {1.0f, 0}, {1.0f + 2e-3f, 0}), Verdict::mismatch);
    // Far away, a t off by far more than the float resolution is still wrong.
    EXPECT_EQ(compare_closest(s, rule, far, {t, 0}, {t + 1.0f, 0}), Verdict::mismatch);
}

TEST(Tolerance, AGrazingIncidenceDisagreementIsATieWhereTheSegmentPassesNearAnEdge) {
    // Nearly parallel to the square's plane, crossing it at (0.5, 0.5), half a unit from every
    // edge: the crossing point is ill-conditioned (a 5e-7 tilt moves it by half a unit), and the
    // segment passes 5e-7 above the edge y = 0, within the tolerance: a miss on the other side ties.
    const Scene s = unit_square();
    const ExactnessRule rule = ExactnessRule::for_scene(s);
    const Ray grazing{{0.5f, -0.5f, 1e-6f}, 0, {0, 1, -1e-6f}};
    EXPECT_EQ(compare_closest(s, rule, grazing, {1.0f, 0}, {}), Verdict::tie);
    // Through the middle at normal incidence, a miss is a mismatch.
    const Ray through{{0.3f, 0.3f, 1}, 0, {0, 0, -1}};
    EXPECT_EQ(compare_closest(s, rule, through, {1.0f, 0}, {}), Verdict::mismatch);
}

TEST(Tolerance, AClosestHitAtTheEndOfAFiniteSegmentIsATie) {
    const Scene s = unit_square();
    const ExactnessRule rule = ExactnessRule::for_scene(s);
    const Ray ends_on_it{{0.3f, 0.3f, 1}, 0, {0, 0, -1}, 1.0f};
    EXPECT_EQ(compare_closest(s, rule, ends_on_it, {1.0f, 0}, {}), Verdict::tie);
    const Ray ends_after{{0.3f, 0.3f, 1}, 0, {0, 0, -1}, 1.5f};
    EXPECT_EQ(compare_closest(s, rule, ends_after, {1.0f, 0}, {}), Verdict::mismatch);
}

}  // namespace
