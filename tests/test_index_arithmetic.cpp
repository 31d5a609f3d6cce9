// The line space's index arithmetic against an independent computation: the slice of a
// coordinate, the patch of a point on a face, the shaft of a segment between two faces
// (linespace/shaft.h, what the traversal's lookup calls). A patch computed by rounding instead
// of flooring, axes swapped, u and v swapped or a clamp lost answers wrong here, though the
// traversal stays exact (a wrong patch only costs or saves a skip that the atlas's cell margin
// makes harmless on the recorded batches).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "linespace/shaft.h"

namespace lsb {
namespace {

/// A node box of different extents per axis, so that an axis mix-up shows.
struct Node {
    Vec3 lo, hi, cell, inv_cell;
    Node(Vec3 lo_, Vec3 hi_, int n) : lo(lo_), hi(hi_) {
        const Vec3 ext = hi - lo;
        cell = ext / float(n);
        inv_cell = Vec3(float(n) / ext.x, float(n) / ext.y, float(n) / ext.z);
    }
};

/// The slice in double: floor((x - lo) / cell), clamped, and whether x is too close to a
/// boundary for the float form to be held to it.
int slice_in_double(float x, float lo, float hi, int n, bool& near_boundary) {
    const double cell = (double(hi) - lo) / n, f = (double(x) - lo) / cell;
    near_boundary = std::fabs(f - std::round(f)) < 1e-4;
    return int(std::clamp(std::floor(f), 0.0, double(n - 1)));
}

TEST(IndexArithmetic, TheSliceOfACoordinateIsTheFloorClamped) {
    // A node of unit cells at the origin: every boundary is an integer, every value exact.
    const int n = 5;
    for (int k = 0; k < n; ++k) {
        EXPECT_EQ(slice_of(float(k), 0.0f, 1.0f, n), std::uint32_t(k)) << "a boundary belongs to the upper slice";
        EXPECT_EQ(slice_of(float(k) + 0.3f, 0.0f, 1.0f, n), std::uint32_t(k));
        EXPECT_EQ(slice_of(float(k) + 0.7f, 0.0f, 1.0f, n), std::uint32_t(k)) << "floor, not round";
        EXPECT_EQ(slice_of(float(k) + 0.999f, 0.0f, 1.0f, n), std::uint32_t(k));
    }
    EXPECT_EQ(slice_of(float(n), 0.0f, 1.0f, n), std::uint32_t(n - 1)) << "the upper face is in the last slice";
    EXPECT_EQ(slice_of(-0.2f, 0.0f, 1.0f, n), 0u) << "clamped below";
    EXPECT_EQ(slice_of(-1e30f, 0.0f, 1.0f, n), 0u);
    EXPECT_EQ(slice_of(5.3f, 0.0f, 1.0f, n), std::uint32_t(n - 1)) << "clamped above";
    EXPECT_EQ(slice_of(1e30f, 0.0f, 1.0f, n), std::uint32_t(n - 1));

    // Any node: the float form agrees with the double one away from the boundaries.
    std::mt19937 rng(7);
    for (int n2 : {2, 3, 7, 9, 16}) {
        const float lo = -3.7f, hi = 5.1f;
        const float inv = float(n2) / (hi - lo);
        std::uniform_real_distribution<float> x(lo - 1.0f, hi + 1.0f);
        int checked = 0;
        for (int i = 0; i < 2000; ++i) {
            const float v = x(rng);
            bool near = false;
            const int want = slice_in_double(v, lo, hi, n2, near);
            if (near) continue;
            ASSERT_EQ(slice_of(v, lo, inv, n2), std::uint32_t(want)) << "n " << n2 << " x " << v;
            ++checked;
        }
        EXPECT_GT(checked, 1900);
    }
}

TEST(IndexArithmetic, ThePatchOfAPointUsesTheFacesTwoAxesInOrder) {
    for (int n : {2, 3, 7, 16}) {
        const Node node(Vec3(-1.0f, 2.0f, 10.0f), Vec3(3.0f, 2.5f, 40.0f), n);
        for (int face = 0; face < kFaceCount; ++face) {
            const int a = face_axis(face), b = (a + 1) % 3, c = (a + 2) % 3;
            for (int u = 0; u < n; ++u)
                for (int v = 0; v < n; ++v)
                    for (const float fu : {0.1f, 0.5f, 0.9f}) {
                        Vec3 p;
                        p[a] = face_side(face) ? node.hi[a] : node.lo[a];
                        p[b] = node.lo[b] + (float(u) + fu) * node.cell[b];
                        p[c] = node.lo[c] + (float(v) + 1.0f - fu) * node.cell[c];
                        const std::uint32_t want = std::uint32_t(u * n + v);
                        // The point itself (t = 0), and as the point at t = 1 of a line reaching it.
                        ASSERT_EQ(patch_of_point(n, face, p, Vec3(0.3f, -0.2f, 0.5f), 0.0f, node.lo, node.inv_cell), want)
                            << "n " << n << " face " << face << " u " << u << " v " << v;
                        const Vec3 from = p - Vec3(0.25f, 0.5f, -0.125f);  // exact: powers of two
                        ASSERT_EQ(patch_of_point(n, face, from, p - from, 1.0f, node.lo, node.inv_cell), want);
                    }
            // Off the face (float error at an edge or corner): clamped into it.
            Vec3 outside = node.lo - Vec3(1e-3f);
            EXPECT_EQ(patch_of_point(n, face, outside, Vec3(1), 0.0f, node.lo, node.inv_cell), 0u);
            outside = node.hi + Vec3(1e-3f);
            EXPECT_EQ(patch_of_point(n, face, outside, Vec3(1), 0.0f, node.lo, node.inv_cell), std::uint32_t(n * n - 1));
        }
    }
}

TEST(IndexArithmetic, TheShaftOfASegmentIsTheShaftOfItsEndPatches) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> frac(0.05f, 0.95f);
    for (int n : {2, 3, 5, 9}) {
        const Node node(Vec3(0.5f, -8.0f, 1.0f), Vec3(2.5f, 8.0f, 1.75f), n);
        std::uniform_int_distribution<int> cell(0, n - 1), face_pick(0, kFaceCount - 1);
        for (int i = 0; i < 3000; ++i) {
            const int fa = face_pick(rng), fb = face_pick(rng);
            auto point_on = [&](int face, int& u, int& v) {
                const int a = face_axis(face), b = (a + 1) % 3, c = (a + 2) % 3;
                u = cell(rng);
                v = cell(rng);
                Vec3 p;
                p[a] = face_side(face) ? node.hi[a] : node.lo[a];
                p[b] = node.lo[b] + (float(u) + frac(rng)) * node.cell[b];
                p[c] = node.lo[c] + (float(v) + frac(rng)) * node.cell[c];
                return p;
            };
            int ua, va, ub, vb;
            const Vec3 pa = point_on(fa, ua, va), pb = point_on(fb, ub, vb);
            const std::uint32_t want = shaft_index(n, patch_index(n, fa, ua, va), patch_index(n, fb, ub, vb));
            // The traversal's call: entry at t_a, exit at t_b of one line (here t = 0 and 1).
            ASSERT_EQ(shaft_of_segment(n, fa, 0.0f, fb, 1.0f, pa, pb - pa, node.lo, node.inv_cell), want)
                << "n " << n << " faces " << fa << " " << fb;
            if (fa != fb) {  // and the same shaft walked the other way
                ASSERT_EQ(shaft_of_segment(n, fb, 0.0f, fa, 1.0f, pb, pa - pb, node.lo, node.inv_cell), want);
            }
        }
    }
}

}  // namespace
}  // namespace lsb
