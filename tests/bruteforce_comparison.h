#pragma once
/// Small synthetic scenes, adversarial ray sets and a per-ray, bit-for-bit comparison against
/// the brute-force reference: what test_grid.cpp and test_octree.cpp share.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <iomanip>
#include <random>
#include <string>
#include <vector>

#include "baselines/bruteforce_accel.h"
#include "core/accel.h"
#include "core/scene.h"

namespace lsb::testing {

inline Scene finalized(Scene s, const std::string& name) {
    s.name = name;
    s.finalize();
    return s;
}

inline void add_triangle(Scene& s, Vec3 a, Vec3 b, Vec3 c) {
    const auto base = std::uint32_t(s.vertices.size());
    s.vertices.insert(s.vertices.end(), {a, b, c});
    s.indices.insert(s.indices.end(), {base, base + 1, base + 2});
}

inline Vec3 random_point(std::mt19937& rng, Vec3 lo, Vec3 hi) {
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    return {lo.x + u(rng) * (hi.x - lo.x), lo.y + u(rng) * (hi.y - lo.y), lo.z + u(rng) * (hi.z - lo.z)};
}

inline Vec3 random_direction(std::mt19937& rng) {
    std::normal_distribution<float> n(0.0f, 1.0f);
    for (;;) {
        const Vec3 d{n(rng), n(rng), n(rng)};
        if (dot(d, d) > 1e-6f) return normalize(d);
    }
}

/// `count` triangles of random size (up to `size`) in [-1,1]^3, a few of them degenerate.
inline Scene triangle_soup(std::uint32_t seed, int count, float size) {
    std::mt19937 rng(seed);
    Scene s;
    for (int i = 0; i < count; ++i) {
        const Vec3 a = random_point(rng, Vec3(-1.0f), Vec3(1.0f));
        const Vec3 b = a + random_direction(rng) * size * std::uniform_real_distribution<float>(0.05f, 1.0f)(rng);
        const Vec3 c = i % 37 == 5 ? b : a + random_direction(rng) * size;  // every 37th is degenerate
        add_triangle(s, a, b, c);
    }
    return finalized(std::move(s), "soup");
}

/// A closed, watertight cube of n x n quads per face (shared vertices), spanning [lo, hi].
inline Scene subdivided_cube(int n, Vec3 lo, Vec3 hi) {
    Scene s;
    for (int axis = 0; axis < 3; ++axis)
        for (int side = 0; side < 2; ++side) {
            const auto base = std::uint32_t(s.vertices.size());
            const int u = (axis + 1) % 3, v = (axis + 2) % 3;
            for (int j = 0; j <= n; ++j)
                for (int i = 0; i <= n; ++i) {
                    Vec3 p;
                    p[axis] = side ? hi[axis] : lo[axis];
                    p[u] = lo[u] + (hi[u] - lo[u]) * float(i) / float(n);
                    p[v] = lo[v] + (hi[v] - lo[v]) * float(j) / float(n);
                    s.vertices.push_back(p);
                }
            for (int j = 0; j < n; ++j)
                for (int i = 0; i < n; ++i) {
                    const std::uint32_t q = base + std::uint32_t(j * (n + 1) + i), r = q + 1;
                    const std::uint32_t q2 = q + std::uint32_t(n + 1), r2 = q2 + 1;
                    s.indices.insert(s.indices.end(), {q, r, r2, q, r2, q2});
                }
        }
    return finalized(std::move(s), "cube");
}

/// An icosphere: the icosahedron subdivided `levels` times, vertices on the unit sphere.
inline Scene icosphere(int levels, Vec3 center, float radius) {
    const float t = (1.0f + std::sqrt(5.0f)) / 2.0f;
    std::vector<Vec3> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                           {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
    std::vector<std::uint32_t> f = {0, 11, 5, 0, 5, 1, 0, 1, 7, 0, 7, 10, 0, 10, 11, 1, 5, 9, 5, 11, 4,
                                    11, 10, 2, 10, 7, 6, 7, 1, 8, 3, 9, 4, 3, 4, 2, 3, 2, 6, 3, 6, 8,
                                    3, 8, 9, 4, 9, 5, 2, 4, 11, 6, 2, 10, 8, 6, 7, 9, 8, 1};
    for (auto& p : v) p = normalize(p);
    for (int l = 0; l < levels; ++l) {
        std::vector<std::uint32_t> next;
        auto midpoint = [&](std::uint32_t a, std::uint32_t b) {  // duplicates are fine: same coordinates
            v.push_back(normalize((v[a] + v[b]) * 0.5f));
            return std::uint32_t(v.size() - 1);
        };
        for (std::size_t i = 0; i < f.size(); i += 3) {
            const std::uint32_t a = f[i], b = f[i + 1], c = f[i + 2];
            const std::uint32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
            next.insert(next.end(), {a, ab, ca, b, bc, ab, c, ca, bc, ab, bc, ca});
        }
        f = std::move(next);
    }
    Scene s;
    for (const auto& p : v) s.vertices.push_back(center + p * radius);
    s.indices = std::move(f);
    return finalized(std::move(s), "icosphere");
}

inline Scene random_spheres(std::uint32_t seed, int count, float max_radius) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> r(0.01f, max_radius);
    Scene s;
    for (int i = 0; i < count; ++i) s.spheres.push_back({random_point(rng, Vec3(-1.0f), Vec3(1.0f)), r(rng)});
    return finalized(std::move(s), "spheres");
}

inline Scene mixed_scene(std::uint32_t seed) {
    Scene s = triangle_soup(seed, 150, 0.4f);
    Scene b = random_spheres(seed + 1, 60, 0.2f);
    s.spheres = b.spheres;
    s.spheres.push_back({Vec3(0.0f), 0.5f});  // a big one among the triangles
    return finalized(std::move(s), "mixed");
}

/// Everything at z = 0: a tessellated square and random triangles in the plane.
inline Scene flat_scene(std::uint32_t seed) {
    Scene s;
    const int n = 8;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) s.vertices.push_back({-1.0f + 2.0f * i / n, -1.0f + 2.0f * j / n, 0.0f});
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const auto q = std::uint32_t(j * (n + 1) + i), q2 = q + std::uint32_t(n + 1);
            s.indices.insert(s.indices.end(), {q, q + 1, q2 + 1, q, q2 + 1, q2});
        }
    std::mt19937 rng(seed);
    for (int i = 0; i < 40; ++i) {
        const Vec3 a = random_point(rng, Vec3(-1.0f, -1.0f, 0.0f), Vec3(1.0f, 1.0f, 0.0f));
        add_triangle(s, a, a + Vec3(0.3f, 0.05f, 0.0f), a + Vec3(-0.1f, 0.25f, 0.0f));
    }
    return finalized(std::move(s), "flat");
}

inline Scene single_triangle() {
    Scene s;
    add_triangle(s, Vec3(-1.0f, -0.5f, 0.2f), Vec3(1.0f, -0.25f, -0.1f), Vec3(0.1f, 0.9f, 0.3f));
    return finalized(std::move(s), "one-triangle");
}

/// `frame` plus primitives placed exactly on the given cell planes (per axis, strictly inside
/// the frame's bounds, so the bounds and hence the cells do not change): axis-aligned
/// triangles lying in a plane, triangles whose edges run along cell edges, spheres touching a
/// plane. Hit points then fall exactly on cell boundaries, where conservative binning matters.
inline Scene with_geometry_on_planes(const Scene& frame, const std::vector<float> (&planes)[3], std::uint32_t seed,
                                     std::vector<Vec3>& targets) {
    std::mt19937 rng(seed);
    Scene s = frame;
    s.triangles.clear();
    s.degenerate.clear();
    const Aabb b = frame.bounds;
    auto pick = [&](int axis) {
        return planes[axis][std::uniform_int_distribution<std::size_t>(0, planes[axis].size() - 1)(rng)];
    };
    auto inside = [&](Vec3 p) { return b.contains(p); };
    for (int i = 0; i < 24; ++i) {
        const int axis = i % 3, u = (axis + 1) % 3, v = (axis + 2) % 3;
        if (planes[axis].empty() || planes[u].empty() || planes[v].empty()) continue;
        // In the plane axis = c, corners on the cell lines u = cu and v = cv (a cell vertex).
        Vec3 a, e1, e2;
        a[axis] = pick(axis);
        a[u] = pick(u);
        a[v] = pick(v);
        e1 = a;
        e2 = a;
        e1[u] = pick(u);
        e2[v] = pick(v);
        if (e1[u] == a[u] || e2[v] == a[v]) continue;
        if (inside(a) && inside(e1) && inside(e2)) {
            add_triangle(s, a, e1, e2);
            Vec3 d = a;  // the fourth corner of the cell-aligned rectangle
            d[u] = e1[u];
            d[v] = e2[v];
            add_triangle(s, e1, d, e2);  // the other half: a shared edge
            targets.insert(targets.end(), {a, e1, e2, (a + e1) * 0.5f, (a + e1 + e2) * (1.0f / 3.0f)});
        }
        // A sphere whose extreme point in +axis touches the plane.
        const float r = 0.05f + 0.1f * std::uniform_real_distribution<float>(0.0f, 1.0f)(rng);
        Vec3 c = a;
        c[axis] -= r;
        if (inside(c - Vec3(r)) && inside(c + Vec3(r))) {
            s.spheres.push_back({c, r});
            targets.push_back(a);
        }
    }
    return finalized(std::move(s), frame.name + "+planes");
}

/// Rays that stress a spatial structure: random origins inside and outside the bounds,
/// origins on the bounds' faces and at given plane coordinates (cell boundaries), axis-parallel
/// and axis-plane-parallel directions, rays aimed at vertices and at `corners` (cell vertices),
/// and finite tfar / positive tnear. Deterministic for a seed.
std::vector<Ray> adversarial_rays(const Scene& scene, std::uint32_t seed, const std::vector<Vec3>& corners,
                                  int random_count = 600);

/// Rays from points inside a closed mesh (within `inner`), random directions.
inline std::vector<Ray> rays_from_inside(std::uint32_t seed, Vec3 lo, Vec3 hi, int count) {
    std::mt19937 rng(seed);
    std::vector<Ray> rays;
    for (int i = 0; i < count; ++i) rays.push_back({random_point(rng, lo, hi), 0.0f, random_direction(rng)});
    return rays;
}

/// Per ray: the same primitive, the same float t (bit pattern), the same occluded flag as
/// brute force. Also checks that tracing with counters gives the same answers. Returns how
/// many rays hit something (so a test can check that it tested something).
int expect_matches_bruteforce(const Accel& accel, const Scene& scene, const std::vector<Ray>& rays,
                               const std::string& label);

/// Builds `accel` over `scene` and runs expect_matches_bruteforce.
inline int build_and_compare(Accel& accel, const Scene& scene, const std::vector<Ray>& rays) {
    accel.build(scene, BuildOptions{});
    return expect_matches_bruteforce(accel, scene, rays, accel.spec() + " on " + scene.name);
}

}  // namespace lsb::testing

// ---- implementation (header-only: each test binary includes it once) ----

namespace lsb::testing {

inline std::vector<Ray> adversarial_rays(const Scene& scene, std::uint32_t seed, const std::vector<Vec3>& corners,
                                         int random_count) {
    std::mt19937 rng(seed);
    std::vector<Ray> rays;
    const Aabb b = scene.bounds.is_empty() ? Aabb{Vec3(-1.0f), Vec3(1.0f)} : scene.bounds;
    const Vec3 ext = max(b.extent(), Vec3(0.1f));
    const Vec3 outer_lo = b.lo - ext * 0.5f, outer_hi = b.hi + ext * 0.5f;
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    auto add = [&](Vec3 o, Vec3 d, float tnear = 0.0f, float tfar = INFINITY) { rays.push_back({o, tnear, d, tfar}); };

    for (int i = 0; i < random_count; ++i) {  // random, a third with a finite segment
        const Vec3 o = random_point(rng, outer_lo, outer_hi);
        const Vec3 d = random_direction(rng) * (i % 5 == 0 ? 3.0f : 1.0f);  // not all unit length
        if (i % 3 == 0) add(o, d, u(rng) * 0.5f, 0.5f + u(rng) * 2.0f);
        else add(o, d);
    }
    for (int i = 0; i < 150; ++i) {  // origins on a face of the bounds, into the box and along it
        Vec3 o = random_point(rng, b.lo, b.hi);
        const int axis = i % 3;
        o[axis] = (i / 3) % 2 ? b.hi[axis] : b.lo[axis];
        Vec3 d = random_direction(rng);
        if (i % 4 == 0) d[axis] = 0.0f;  // grazing along the face
        add(o, d);
    }
    const Vec3 axes[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    for (int i = 0; i < 180; ++i) {  // axis-parallel, from random points, from outside and inside
        const Vec3 o = random_point(rng, i % 2 ? b.lo : outer_lo, i % 2 ? b.hi : outer_hi);
        const Vec3 d = axes[i % 6];
        if (i % 7 == 0) add(o, d, 0.1f, 0.9f);
        else add(o, d);
    }
    for (int i = 0; i < 90; ++i) {  // parallel to one axis' planes: (1, 1, 0) and friends, with -0
        Vec3 d = random_direction(rng);
        d[i % 3] = (i / 3) % 2 ? 0.0f : -0.0f;
        add(random_point(rng, outer_lo, outer_hi), d);
    }
    for (std::size_t i = 0; i < corners.size(); ++i) {  // through and from cell vertices
        const Vec3 o = random_point(rng, outer_lo, outer_hi);
        add(o, corners[i] - o);
        add(corners[i], random_direction(rng));
        add(corners[i], axes[i % 6]);
        Vec3 d = axes[(i + 1) % 6] + axes[(i + 2) % 6];  // along a cell face diagonal
        add(corners[i], d);
    }
    for (std::size_t i = 0; i < scene.vertices.size() && i < 120; ++i) {  // through mesh vertices
        const Vec3 o = random_point(rng, outer_lo, outer_hi);
        add(o, scene.vertices[i] - o);
        add(o, scene.vertices[i] - o, 0.0f, 1.0f);  // tfar exactly at the vertex
    }
    for (std::size_t i = 0; i < scene.spheres.size() && i < 60; ++i) {  // at sphere centres, from inside
        add(scene.spheres[i].center, random_direction(rng));
        const Vec3 o = random_point(rng, outer_lo, outer_hi);
        add(o, scene.spheres[i].center - o);
    }
    return rays;
}

inline int expect_matches_bruteforce(const Accel& accel, const Scene& scene, const std::vector<Ray>& rays,
                                      const std::string& label) {
    auto reference = make_bruteforce_accel();
    reference->build(scene, BuildOptions{});
    const std::size_t n = rays.size();
    std::vector<Hit> want(n), got(n), got_counted(n);
    std::vector<std::uint8_t> want_occ(n), got_occ(n), got_occ_counted(n);
    reference->intersect(rays, want, nullptr);
    reference->occluded(rays, want_occ, nullptr);
    accel.intersect(rays, got, nullptr);
    accel.occluded(rays, got_occ, nullptr);
    TraceCounters counters;
    accel.intersect(rays, got_counted, &counters);
    accel.occluded(rays, got_occ_counted, &counters);

    int mismatches = 0, hits = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const Ray& r = rays[i];
        hits += want[i].found();
        const bool same = got[i].prim == want[i].prim &&
                          std::bit_cast<std::uint32_t>(got[i].t) == std::bit_cast<std::uint32_t>(want[i].t) &&
                          got_occ[i] == want_occ[i] && got_counted[i].prim == got[i].prim &&
                          std::bit_cast<std::uint32_t>(got_counted[i].t) == std::bit_cast<std::uint32_t>(got[i].t) &&
                          got_occ_counted[i] == got_occ[i];
        if (!same && ++mismatches <= 10) {
            ADD_FAILURE() << std::setprecision(9) << label << ", ray " << i << " org (" << r.org.x << ", " << r.org.y
                          << ", " << r.org.z << ") dir (" << r.dir.x << ", " << r.dir.y << ", " << r.dir.z << ") ["
                          << r.tnear << ", " << r.tfar << "]: got prim " << got[i].prim << " t " << got[i].t << " occluded "
                          << int(got_occ[i]) << ", brute force prim " << want[i].prim << " t " << want[i].t
                          << " occluded " << int(want_occ[i]);
        }
    }
    EXPECT_EQ(mismatches, 0) << label << ": " << mismatches << " of " << n << " rays differ";
    if (n > 0 && scene.prim_count() > 0) {
        EXPECT_GT(counters.node_visits, 0u) << label;
        EXPECT_GT(counters.prim_tests, 0u) << label;
    }
    return hits;
}

}  // namespace lsb::testing
