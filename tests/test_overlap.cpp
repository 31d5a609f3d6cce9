// The binning overlap tests: TriangleBoxTester (set up once per triangle, used by every
// builder) against the reference triangle_overlaps_box and against exactly known answers.
// The property protected: a triangle is binned into every closed box it touches.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>

#include "core/overlap.h"

using namespace lsb;

namespace {

/// How far apart the closed sets are, as the best separating-axis gap over the 13 axes
/// evaluated in long double, divided by |L|_1 * B (B: the largest coordinate magnitude):
/// > 0 separated, <= 0 overlapping. Far more accurate than the double tests (the edges are
/// exact, the axes carry 64-bit mantissas), so it serves as the exact answer outside a band
/// of a few 1e-19.
long double normalized_separation(const Triangle& t, const Aabb& box) {
    using LD = long double;
    const LD v[3][3] = {{t.a.x, t.a.y, t.a.z}, {t.b.x, t.b.y, t.b.z}, {t.c.x, t.c.y, t.c.z}};
    const LD lo[3] = {box.lo.x, box.lo.y, box.lo.z}, hi[3] = {box.hi.x, box.hi.y, box.hi.z};
    LD b = 0;
    for (int a = 0; a < 3; ++a) {
        b = std::max({b, std::fabs(lo[a]), std::fabs(hi[a])});
        for (const auto& p : v) b = std::max(b, std::fabs(p[a]));
    }
    if (b == 0) return -1;
    LD best = -INFINITY;
    auto consider = [&](LD x, LD y, LD z) {
        const LD l[3] = {x, y, z};
        const LD l1 = std::fabs(x) + std::fabs(y) + std::fabs(z);
        if (l1 == 0) return;
        LD pmin = INFINITY, pmax = -INFINITY, blo = 0, bhi = 0;
        for (const auto& p : v) {
            const LD d = l[0] * p[0] + l[1] * p[1] + l[2] * p[2];
            pmin = std::min(pmin, d), pmax = std::max(pmax, d);
        }
        for (int a = 0; a < 3; ++a) {
            blo += std::min(l[a] * lo[a], l[a] * hi[a]);
            bhi += std::max(l[a] * lo[a], l[a] * hi[a]);
        }
        best = std::max(best, std::max(blo - pmax, pmin - bhi) / (l1 * b));
    };
    consider(1, 0, 0), consider(0, 1, 0), consider(0, 0, 1);
    LD e[3][3];
    for (int i = 0; i < 3; ++i)
        for (int a = 0; a < 3; ++a) e[i][a] = v[(i + 1) % 3][a] - v[i][a];
    consider(e[0][1] * e[1][2] - e[0][2] * e[1][1], e[0][2] * e[1][0] - e[0][0] * e[1][2],
             e[0][0] * e[1][1] - e[0][1] * e[1][0]);
    for (const auto& d : e) consider(0, d[2], -d[1]), consider(-d[2], 0, d[0]), consider(d[1], -d[0], 0);
    return best;
}

/// Below this normalized gap (either sign) the double tests may legitimately disagree with
/// the exact answer: the reference rounds its centred coordinates, edges and 9 products
/// (a few 1e-16 relative), the tester widens every interval by its slack of 32 units of
/// rounding (3.6e-15 relative). 1e-13 is thirty times the larger; binning_margin is 1e-5.
constexpr long double kBand = 1e-13L;

/// Applies an exact transform: swap of axes, sign flips, scale by 2^k, then a translation
/// by a multiple of the scale (all coordinates stay exactly representable).
struct ExactTransform {
    std::array<int, 3> perm{0, 1, 2};
    std::array<float, 3> sign{1, 1, 1};
    int exponent = 0;
    std::array<float, 3> offset{0, 0, 0};  // in units of the scale

    /// Whether the transform maps p without rounding (no overflow, no lost low bits).
    bool exact(Vec3 p) const {
        for (int a = 0; a < 3; ++a) {
            const double q = std::ldexp(double(sign[a]) * p[perm[a]] + offset[a], exponent);
            if (!std::isfinite(q) || double(float(q)) != q || (q != 0 && std::fabs(q) < 0x1p-126)) return false;
        }
        return true;
    }
    bool exact(const Triangle& t) const { return exact(t.a) && exact(t.b) && exact(t.c); }
    bool exact(const Aabb& b) const { return exact(b.lo) && exact(b.hi); }

    Vec3 operator()(Vec3 p) const {
        Vec3 q;
        for (int a = 0; a < 3; ++a) q[a] = std::ldexp(sign[a] * p[perm[a]] + offset[a], exponent);
        return q;
    }
    Triangle operator()(const Triangle& t) const { return {(*this)(t.a), (*this)(t.b), (*this)(t.c)}; }
    Aabb operator()(const Aabb& b) const {
        const Vec3 p = (*this)(b.lo), q = (*this)(b.hi);
        return {min(p, q), max(p, q)};
    }
};

std::vector<ExactTransform> exact_transforms() {
    std::vector<ExactTransform> out;
    const std::array<std::array<int, 3>, 3> perms{{{0, 1, 2}, {1, 2, 0}, {2, 0, 1}}};
    for (int e : {-120, -60, -10, 0, 10, 60, 120})
        for (const auto& p : perms)
            for (int s = 0; s < 8; ++s)
                for (float off : {0.0f, -3.0f, 1024.0f}) {
                    ExactTransform t;
                    t.perm = p;
                    t.exponent = e;
                    for (int a = 0; a < 3; ++a) t.sign[a] = (s >> a) & 1 ? -1.0f : 1.0f;
                    t.offset = {off, -off, 0.5f * off};
                    out.push_back(t);
                }
    return out;
}

/// Touching configurations against the box [0, 1]^3 whose exact answer is "overlap":
/// they share a corner, a point of an edge, a segment, a face region, and nothing more.
struct Case {
    const char* what;
    Triangle tri;
    bool overlaps;
};
const Aabb kUnit{{0, 0, 0}, {1, 1, 1}};
const Case kCases[] = {
    {"vertex on the box corner", {{1, 1, 1}, {2, 1.5f, 1.25f}, {1.5f, 2, 3}}, true},
    {"plane x+z=2 touching the box edge x=z=1", {{0.5f, 0.5f, 1.5f}, {1.5f, 0.5f, 0.5f}, {1.5f, 3, 0.5f}}, true},
    {"edge crossing the box edge x=y=1 at one point", {{2, 0, 0.5f}, {0, 2, 0.5f}, {2, 2, 3}}, true},
    {"flat on the face z=1", {{0.25f, 0.25f, 1}, {0.75f, 0.25f, 1}, {0.25f, 0.75f, 1}}, true},
    {"flat on the face z=1, larger than it", {{-4, -4, 1}, {8, -4, 1}, {-4, 8, 1}}, true},
    {"in the plane z=1, touching the face with a vertex", {{1, 1, 1}, {3, 1, 1}, {1, 3, 1}}, true},
    {"in the plane z=1, touching the face's edge with an edge", {{1, -1, 1}, {1, 2, 1}, {3, 0.5f, 1}}, true},
    {"vertex on a face centre from outside", {{0.5f, 0.5f, 1}, {0, 0, 2}, {1, 0.25f, 3}}, true},
    {"sliver touching the corner", {{1, 1, 1}, {3, 3, 3}, {2, 2, 2.0000002384185791f}}, true},
    {"zero area (collinear) touching the corner", {{1, 1, 1}, {2, 2, 2}, {3, 3, 3}}, true},
    {"zero area (one point) on the corner", {{1, 1, 1}, {1, 1, 1}, {1, 1, 1}}, true},
    {"inside", {{0.25f, 0.25f, 0.25f}, {0.75f, 0.25f, 0.5f}, {0.5f, 0.75f, 0.75f}}, true},
    {"enclosing the box's cross-section", {{-8, -8, 0.5f}, {16, -8, 0.5f}, {-8, 16, 0.5f}}, true},
    // One float step (2^-23 relative) outside: separated by far more than any rounding.
    {"vertex just past the corner", {{1.00000012f, 1, 1}, {2, 1.5f, 1.25f}, {1.5f, 2, 3}}, false},
    {"plane x+z=2 shifted out", {{0.5f, 0.5f, 1.50000012f}, {1.50000012f, 0.5f, 0.5f}, {1.5f, 3, 0.50000006f}}, false},
    {"just above the face z=1", {{0.25f, 0.25f, 1.00000012f}, {0.75f, 0.25f, 1.00000012f}, {0.25f, 0.75f, 1.00000012f}}, false},
    {"edge just past the box edge x=y=1", {{2, 0.00000024f, 0.5f}, {0.00000024f, 2, 0.5f}, {2, 2, 3}}, false},
};

}  // namespace

TEST(TriangleBoxTester, TouchingConfigurationsAreExactUnderExactTransforms) {
    int reference_misses = 0;
    for (const Case& c : kCases) {
        EXPECT_EQ(normalized_separation(c.tri, kUnit) <= 0, c.overlaps) << c.what;  // the cases are what they say
        int transformed = 0;
        for (const ExactTransform& t : exact_transforms()) {
            if (!t.exact(c.tri) || !t.exact(kUnit)) continue;
            ++transformed;
            const Triangle tri = t(c.tri);
            const Aabb box = t(kUnit);
            for (int rot = 0; rot < 3; ++rot) {
                const Triangle r = rot == 0 ? tri : rot == 1 ? Triangle{tri.b, tri.c, tri.a} : Triangle{tri.c, tri.a, tri.b};
                ASSERT_EQ(TriangleBoxTester(r).overlaps(box), c.overlaps)
                    << c.what << ", exponent " << t.exponent << ", offset " << t.offset[0] << ", rotation " << rot;
                reference_misses += triangle_overlaps_box(r, box) != c.overlaps;
            }
        }
        EXPECT_GE(transformed, 100) << c.what;  // scales 2^-60 .. 2^60 at least, every symmetry
    }
    // For information: the reference rounds its centred coordinates and may miss a touch.
    std::printf("reference disagrees with the exact answer on %d touching cases\n", reference_misses);
}

TEST(TriangleBoxTester, AgreesWithReferenceOnRandomPairsOutsideARoundingBand) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    std::uniform_int_distribution<int> exponent(-100, 100), kind(0, 3);
    int tested = 0, in_band = 0, overlapping = 0;
    long double widest_disagreement = 0;
    for (int i = 0; i < 200000; ++i) {
        const float scale = std::ldexp(1.0f, exponent(rng));
        const Vec3 centre = Vec3(u(rng), u(rng), u(rng)) * scale * (kind(rng) == 0 ? 1000.0f : 1.0f);
        const Vec3 half = Vec3(std::fabs(u(rng)), std::fabs(u(rng)), std::fabs(u(rng))) * (0.5f * scale) + Vec3(1e-3f * scale);
        const Aabb box{centre - half, centre + half};
        Vec3 p[3];
        const int k = kind(rng);
        for (Vec3& q : p) q = centre + Vec3(u(rng), u(rng), u(rng)) * (scale * (k == 1 ? 0.2f : 1.5f));
        if (k == 2) p[2] = p[0] + (p[1] - p[0]) * 0.5f + Vec3(u(rng), u(rng), u(rng)) * (scale * 1e-6f);  // sliver
        if (k == 3) p[0].z = p[1].z = p[2].z = (u(rng) < 0 ? box.lo.z : box.hi.z);  // on the plane of a face
        const Triangle tri{p[0], p[1], p[2]};
        const long double s = normalized_separation(tri, box);
        const bool tester = TriangleBoxTester(tri).overlaps(box), reference = triangle_overlaps_box(tri, box);
        ++tested;
        overlapping += tester;
        if (std::fabs(s) < kBand) {
            ++in_band;
            EXPECT_TRUE(tester || s > 0) << "the tester missed an exact overlap, gap " << double(s);
        } else {
            ASSERT_EQ(tester, s <= 0) << "i=" << i << " gap " << double(s);
            ASSERT_EQ(reference, s <= 0) << "i=" << i << " gap " << double(s);
        }
        if (tester != reference) widest_disagreement = std::max(widest_disagreement, std::fabs(s));
    }
    std::printf("%d pairs, %d overlapping, %d within the band, widest tester/reference disagreement %.3g\n", tested,
                overlapping, in_band, double(widest_disagreement));
    EXPECT_GT(overlapping, tested / 10);  // the pairs are not trivially separated
    EXPECT_LT(widest_disagreement, kBand);
}

TEST(TriangleBoxTester, RowsAgreeWithSingleBoxes) {
    // The way the builders use it: one row of cells along x with shared y and z bounds.
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    for (int i = 0; i < 2000; ++i) {
        const Triangle tri{{u(rng), u(rng), u(rng)}, {u(rng), u(rng), u(rng)}, {u(rng), u(rng), u(rng)}};
        const TriangleBoxTester tester(tri);
        const float y0 = u(rng), z0 = u(rng), y1 = y0 + 0.25f, z1 = z0 + 0.25f;
        TriangleBoxTester::Row row;
        const bool row_open = tester.begin_row(y0, y1, z0, z1, -1.0f, 1.0f, row);
        for (int x = 0; x < 8; ++x) {
            const Aabb box{{-1.0f + 0.25f * x, y0, z0}, {-0.75f + 0.25f * x, y1, z1}};
            const long double s = normalized_separation(tri, box);
            const bool in_row = row_open && tester.overlaps_in_row(row, box.lo.x, box.hi.x);
            if (std::fabs(s) < kBand) continue;  // the row's slack may differ from the box's there
            EXPECT_EQ(in_row, s <= 0) << "i=" << i << " x=" << x;
            EXPECT_EQ(in_row, tester.overlaps(box)) << "i=" << i << " x=" << x;
        }
    }
}
