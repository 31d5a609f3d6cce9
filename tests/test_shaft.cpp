// Patches, shafts and the mask atlas (paper, sections 3.2 and 3.3).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "linespace/mask_atlas.h"
#include "linespace/ntree_node.h"
#include "linespace/shaft.h"

namespace lsb {
namespace {

// ---------------------------------------------------------------------------------------
// Shaft indexing

TEST(Shaft, CountIs15NToTheFourthAndIndexIsASymmetricBijection) {
    for (int n = 2; n <= 12; ++n) {
        SCOPED_TRACE(n);
        const std::uint32_t count = shaft_count(n);
        ASSERT_EQ(count, 15u * n * n * n * n);
        std::vector<std::uint8_t> seen(count, 0);
        std::uint32_t pairs = 0;
        for (std::uint32_t a = 0; a < patch_count(n); ++a) {
            for (std::uint32_t b = a + 1; b < patch_count(n); ++b) {
                if (patch_coord(n, a).face == patch_coord(n, b).face) continue;
                const std::uint32_t s = shaft_index(n, a, b);
                ASSERT_LT(s, count);
                ASSERT_EQ(s, shaft_index(n, b, a));
                ASSERT_EQ(seen[s], 0) << "shaft " << s << " reached twice";
                seen[s] = 1;
                const auto [pa, pb] = shaft_patches(n, s);
                ASSERT_EQ(pa, a);
                ASSERT_EQ(pb, b);
                ++pairs;
            }
        }
        EXPECT_EQ(pairs, count);  // onto: every index is reached
    }
}

TEST(Shaft, SameFacePairsAreRejected) {
    for (int n : {2, 5, 9}) {
        for (int face = 0; face < kFaceCount; ++face) {
            EXPECT_EQ(shaft_index(n, patch_index(n, face, 0, 0), patch_index(n, face, n - 1, n - 1)), kNoShaft);
            EXPECT_EQ(shaft_index(n, patch_index(n, face, 1, 0), patch_index(n, face, 1, 0)), kNoShaft);
        }
    }
}

TEST(Shaft, TheTraversalsFormWithoutDivisionsEqualsShaftIndex) {
    for (int n : {2, 3, 7, 16}) {
        const std::uint32_t n2 = std::uint32_t(n) * std::uint32_t(n);
        std::uint64_t checked = 0;
        for (std::uint32_t a = 0; a < patch_count(n); a += (n > 7 ? 5 : 1))
            for (std::uint32_t b = 0; b < patch_count(n); b += (n > 7 ? 3 : 1)) {
                const int fa = int(a / n2), fb = int(b / n2);
                ASSERT_EQ(shaft_of_faces(n, fa, a % n2, fb, b % n2), shaft_index(n, a, b)) << n << " " << a << " " << b;
                ++checked;
            }
        EXPECT_GE(checked, 576u);  // every pair for n = 2 (24 patches), a sample above 7
    }
}

TEST(Shaft, PatchCoordInvertsPatchIndex) {
    const int n = 7;
    for (int f = 0; f < kFaceCount; ++f)
        for (int u = 0; u < n; ++u)
            for (int v = 0; v < n; ++v) {
                const PatchCoord c = patch_coord(n, patch_index(n, f, u, v));
                EXPECT_EQ(c.face, f);
                EXPECT_EQ(c.u, u);
                EXPECT_EQ(c.v, v);
            }
}

// ---------------------------------------------------------------------------------------
// Mask atlas

/// A point of the closed patch in node coordinates (child cells of size 1), with its two
/// in-face coordinates random, on a patch edge or on a patch corner.
std::array<double, 3> point_on_patch(int n, std::uint32_t patch, std::mt19937& rng) {
    const PatchCoord p = patch_coord(n, patch);
    const int a = face_axis(p.face), b = (a + 1) % 3, c = (a + 2) % 3;
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    auto coordinate = [&](int lo) {
        const double r = unit(rng);
        if (r < 0.2) return double(lo);      // on the lower edge
        if (r < 0.4) return double(lo + 1);  // on the upper edge
        return lo + unit(rng);
    };
    std::array<double, 3> x{};
    x[a] = face_side(p.face) * n;
    x[b] = coordinate(p.u);
    x[c] = coordinate(p.v);
    return x;
}

/// Whether the segment [p, q] meets the closed unit cell (x, y, z): exact slab clipping in double.
bool segment_meets_cell(const std::array<double, 3>& p, const std::array<double, 3>& q, int x, int y, int z) {
    const int c[3] = {x, y, z};
    double t0 = 0.0, t1 = 1.0;
    for (int a = 0; a < 3; ++a) {
        const double d = q[a] - p[a];
        if (d == 0.0) {
            if (p[a] < c[a] || p[a] > c[a] + 1) return false;
            continue;
        }
        double ta = (c[a] - p[a]) / d, tb = (c[a] + 1 - p[a]) / d;
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
    }
    return t0 <= t1;
}

/// Every child cell a segment between the shaft's patches passes through, found by exact
/// clipping against every cell and by fine sampling, must be marked for that shaft.
void expect_conservative(int n, const MaskAtlas& atlas, int shafts, bool with_clipping, std::mt19937& rng) {
    std::uniform_int_distribution<std::uint32_t> pick(0, shaft_count(n) - 1);
    int failures = 0;
    for (int i = 0; i < shafts && failures < 5; ++i) {
        const std::uint32_t s = pick(rng);
        const auto [pa, pb] = shaft_patches(n, s);
        const auto p = point_on_patch(n, pa, rng), q = point_on_patch(n, pb, rng);
        std::vector<std::uint8_t> passes(std::size_t(n) * n * n, 0);
        for (int k = 0; k <= 2000; ++k) {
            const double t = k / 2000.0;
            int c[3];
            for (int a = 0; a < 3; ++a)
                c[a] = std::clamp(int(std::floor(p[a] + t * (q[a] - p[a]))), 0, n - 1);
            passes[cell_index(n, c[0], c[1], c[2])] = 1;
        }
        if (with_clipping)
            for (int z = 0; z < n; ++z)
                for (int y = 0; y < n; ++y)
                    for (int x = 0; x < n; ++x)
                        if (segment_meets_cell(p, q, x, y, z)) passes[cell_index(n, x, y, z)] = 1;
        for (std::uint32_t cell = 0; cell < passes.size(); ++cell) {
            if (passes[cell] && !atlas.touches(s, cell)) {
                ADD_FAILURE() << "N=" << n << " shaft " << s << " misses cell " << cell << " of segment (" << p[0]
                              << "," << p[1] << "," << p[2] << ")-(" << q[0] << "," << q[1] << "," << q[2] << ")";
                ++failures;
            }
        }
    }
}

TEST(MaskAtlas, IsConservativeForSegmentsBetweenThePatches) {
    std::mt19937 rng(7);
    for (int n : {2, 3, 5, 8}) {
        const MaskAtlas atlas(n);
        expect_conservative(n, atlas, n <= 5 ? 4000 : 1500, true, rng);
    }
}

TEST(MaskAtlas, WithoutCellMarginIsStillConservativeOnSampledSegments) {
    std::mt19937 rng(11);
    for (int n : {2, 3, 5}) {
        const MaskAtlas atlas(n, 0);
        expect_conservative(n, atlas, 3000, false, rng);
    }
}

TEST(MaskAtlas, StraightPrismTouchesOnlyItsColumnAndTheNeighboursItsBoundaryTouches) {
    // N = 4: the shaft between patch (u, v) of the z = 0 face and patch (u, v) of the z = N face
    // is the prism [u, u+1] x [v, v+1] x [0, N] (on a z face, u runs along x and v along y).
    // Closed cells: it touches its own column and, on their shared faces and edges, the 8
    // neighbouring columns; nothing else, with or without the 1/16-cell margin.
    const int n = 4;
    for (int margin : {0, kAtlasCellMargin}) {
        const MaskAtlas atlas(n, margin);
        for (int u = 0; u < n; ++u)
            for (int v = 0; v < n; ++v) {
                const std::uint32_t s =
                    shaft_index(n, patch_index(n, face_of(2, 0), u, v), patch_index(n, face_of(2, 1), u, v));
                for (int z = 0; z < n; ++z)
                    for (int y = 0; y < n; ++y)
                        for (int x = 0; x < n; ++x) {
                            const bool expected = std::abs(x - u) <= 1 && std::abs(y - v) <= 1;
                            EXPECT_EQ(atlas.touches(s, cell_index(n, x, y, z)), expected)
                                << "margin " << margin << " patch " << u << "," << v << " cell " << x << "," << y
                                << "," << z;
                        }
            }
    }
}

TEST(MaskAtlas, IsNotTriviallyFull) {
    const int n = 6;
    const MaskAtlas atlas(n);
    std::uint64_t set = 0;
    for (std::uint32_t cell = 0; cell < std::uint32_t(n * n * n); ++cell)
        for (std::uint32_t s = 0; s < shaft_count(n); ++s) set += atlas.touches(s, cell);
    const double fraction = double(set) / (double(n * n * n) * shaft_count(n));
    EXPECT_GT(fraction, 0.01);
    EXPECT_LT(fraction, 0.5) << "a shaft should touch a small part of the node";
    // Padding bits past the last shaft stay clear.
    for (std::uint32_t cell = 0; cell < std::uint32_t(n * n * n); ++cell)
        for (std::uint32_t s = shaft_count(n); s < atlas.words_per_mask() * 64; ++s)
            ASSERT_FALSE(shaft_bit(atlas.mask(cell), s));
}

/// Independent exact decision: separating-axis test in integers (atlas coordinates) between
/// the hull of the 8 patch corners and the enlarged cell. Candidate axes: the box axes and
/// every cross product of two directions among the axes and the 16 corner-to-corner vectors,
/// a superset of the hull's face normals and of its edges crossed with the box's edges.
bool sat_touches(int n, std::uint32_t patch_a, std::uint32_t patch_b, int x, int y, int z, int margin) {
    using V = std::array<std::int64_t, 3>;
    auto corners = [&](std::uint32_t patch) {
        const PatchCoord p = patch_coord(n, patch);
        const int a = face_axis(p.face), b = (a + 1) % 3, c = (a + 2) % 3;
        std::array<V, 4> out{};
        for (int k = 0; k < 4; ++k) {
            out[k][a] = std::int64_t(face_side(p.face)) * n * kAtlasScale;
            out[k][b] = std::int64_t(p.u + (k & 1)) * kAtlasScale;
            out[k][c] = std::int64_t(p.v + (k >> 1)) * kAtlasScale;
        }
        return out;
    };
    const auto ca = corners(patch_a), cb = corners(patch_b);
    std::vector<V> hull(ca.begin(), ca.end());
    hull.insert(hull.end(), cb.begin(), cb.end());
    const int cell[3] = {x, y, z};
    std::vector<V> box;
    for (int k = 0; k < 8; ++k) {
        V v;
        for (int a = 0; a < 3; ++a) v[a] = (cell[a] + ((k >> a) & 1)) * std::int64_t(kAtlasScale) + ((k >> a) & 1 ? margin : -margin);
        box.push_back(v);
    }
    std::vector<V> dirs = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (const V& p : ca)
        for (const V& q : cb) dirs.push_back({q[0] - p[0], q[1] - p[1], q[2] - p[2]});
    std::vector<V> axes = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (std::size_t i = 0; i < dirs.size(); ++i)
        for (std::size_t j = i + 1; j < dirs.size(); ++j) {
            const V& a = dirs[i];
            const V& b = dirs[j];
            const V c{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
            if (c[0] != 0 || c[1] != 0 || c[2] != 0) axes.push_back(c);
        }
    for (const V& ax : axes) {
        auto span = [&](const std::vector<V>& pts) {
            std::int64_t lo = INT64_MAX, hi = INT64_MIN;
            for (const V& p : pts) {
                const std::int64_t d = p[0] * ax[0] + p[1] * ax[1] + p[2] * ax[2];
                lo = std::min(lo, d);
                hi = std::max(hi, d);
            }
            return std::pair{lo, hi};
        };
        const auto [hlo, hhi] = span(hull);
        const auto [blo, bhi] = span(box);
        if (hhi < blo || bhi < hlo) return false;
    }
    return true;
}

TEST(MaskAtlas, MatchesAnIndependentExactSeparatingAxisTest) {
    for (int n : {2, 3}) {
        for (int margin : {0, kAtlasCellMargin}) {
            const MaskAtlas atlas(n, margin);
            int mismatches = 0;
            for (std::uint32_t s = 0; s < shaft_count(n) && mismatches < 5; ++s) {
                const auto [pa, pb] = shaft_patches(n, s);
                for (int z = 0; z < n; ++z)
                    for (int y = 0; y < n; ++y)
                        for (int x = 0; x < n; ++x) {
                            const bool sat = sat_touches(n, pa, pb, x, y, z, margin);
                            const bool lp = shaft_touches_cell(n, pa, pb, x, y, z, margin);
                            const bool bit = atlas.touches(s, cell_index(n, x, y, z));
                            if (sat != lp || lp != bit) {
                                ADD_FAILURE() << "N=" << n << " margin " << margin << " shaft " << s << " cell " << x
                                              << "," << y << "," << z << ": SAT " << sat << ", LP " << lp
                                              << ", atlas " << bit;
                                ++mismatches;
                            }
                        }
            }
        }
    }
}

TEST(MaskAtlas, BytesMatchTheBrief) {
    EXPECT_EQ(MaskAtlas::bytes_for(10), 1000ull * shaft_words(10) * 8);
    EXPECT_NEAR(double(MaskAtlas::bytes_for(10)), 18.75e6, 0.01e6);
    const MaskAtlas atlas(4);
    EXPECT_EQ(atlas.bytes(), MaskAtlas::bytes_for(4));
}


TEST(ShaftRows, AtFullResolutionAreTheAtlasTransposed) {
    for (int n : {2, 3, 5}) {
        const MaskAtlas atlas(n);
        const ShaftRows rows(n, n);
        EXPECT_EQ(rows.words_per_row(), cell_words(n));
        for (std::uint32_t s = 0; s < shaft_count(n); ++s)
            for (std::uint32_t cell = 0; cell < std::uint32_t(n * n * n); ++cell)
                ASSERT_EQ(rows.touches(s, cell), atlas.touches(s, cell)) << "N=" << n << " shaft " << s;
    }
}

TEST(ShaftRows, ACoarseShaftTouchesExactlyTheCellsOfItsFineShafts) {
    // Coarse patch U of M is the union of the fine patches u with floor(u M / N) = U; the hull
    // of two unions is the union of the fine pairs' hulls, so the rows must be the ORs.
    for (auto [n, m] : {std::pair{4, 2}, {5, 3}, {6, 4}}) {
        const ShaftRows fine(n, n), coarse(n, m);
        std::vector<std::vector<std::uint64_t>> expected(shaft_count(m), std::vector<std::uint64_t>(cell_words(n), 0));
        for (std::uint32_t s = 0; s < shaft_count(n); ++s) {
            const auto [pa, pb] = shaft_patches(n, s);
            const PatchCoord a = patch_coord(n, pa), b = patch_coord(n, pb);
            const std::uint32_t ca = patch_index(m, a.face, a.u * m / n, a.v * m / n);
            const std::uint32_t cb = patch_index(m, b.face, b.u * m / n, b.v * m / n);
            auto& row = expected[shaft_index(m, ca, cb)];
            for (std::uint32_t k = 0; k < cell_words(n); ++k) row[k] |= fine.row(s)[k];
        }
        for (std::uint32_t s = 0; s < shaft_count(m); ++s)
            for (std::uint32_t k = 0; k < cell_words(n); ++k)
                ASSERT_EQ(coarse.row(s)[k], expected[s][k]) << "N=" << n << " M=" << m << " shaft " << s;
    }
}

}  // namespace
}  // namespace lsb
