#include "tests/support/test_scenes.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <utility>

namespace lsb::testing {

Scene finalized(Scene s, const std::string& name) {
    s.name = name;
    s.finalize();
    return s;
}

void add_triangle(Scene& s, Vec3 a, Vec3 b, Vec3 c) {
    const auto base = std::uint32_t(s.vertices.size());
    s.vertices.insert(s.vertices.end(), {a, b, c});
    s.indices.insert(s.indices.end(), {base, base + 1, base + 2});
}

void append(Scene& into, const Scene& from) {
    const auto base = std::uint32_t(into.vertices.size());
    into.vertices.insert(into.vertices.end(), from.vertices.begin(), from.vertices.end());
    for (std::uint32_t i : from.indices) into.indices.push_back(base + i);
    into.spheres.insert(into.spheres.end(), from.spheres.begin(), from.spheres.end());
}

Vec3 random_point(std::mt19937& rng, Vec3 lo, Vec3 hi) {
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    return {lo.x + u(rng) * (hi.x - lo.x), lo.y + u(rng) * (hi.y - lo.y), lo.z + u(rng) * (hi.z - lo.z)};
}

Vec3 random_direction(std::mt19937& rng) {
    std::normal_distribution<float> n(0.0f, 1.0f);
    for (;;) {
        const Vec3 d{n(rng), n(rng), n(rng)};  // braces: evaluated left to right
        if (dot(d, d) > 1e-6f) return normalize(d);
    }
}

Scene triangle_soup(std::uint32_t seed, int count, float size, const Aabb& region) {
    std::mt19937 rng(seed);
    Scene s;
    for (int i = 0; i < count; ++i) {
        const Vec3 a = random_point(rng, region.lo, region.hi);
        const Vec3 b = a + random_direction(rng) * size * std::uniform_real_distribution<float>(0.05f, 1.0f)(rng);
        const Vec3 c = i % 37 == 5 ? b : a + random_direction(rng) * size;  // every 37th is degenerate
        add_triangle(s, a, b, c);
    }
    return finalized(std::move(s), "soup");
}

Scene random_spheres(std::uint32_t seed, int count, float max_radius, const Aabb& region) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> r(0.01f, max_radius);
    Scene s;
    for (int i = 0; i < count; ++i) s.spheres.push_back({random_point(rng, region.lo, region.hi), r(rng)});
    return finalized(std::move(s), "spheres");
}

Scene mixed_scene(std::uint32_t seed) {
    Scene s = triangle_soup(seed, 150, 0.4f);
    append(s, random_spheres(seed + 1, 60, 0.2f));
    s.spheres.push_back({Vec3(0.0f), 0.5f});  // a big one among the triangles
    return finalized(std::move(s), "mixed");
}

Scene flat_scene(std::uint32_t seed) {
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

Scene single_triangle() {
    Scene s;
    add_triangle(s, Vec3(-1.0f, -0.5f, 0.2f), Vec3(1.0f, -0.25f, -0.1f), Vec3(0.1f, 0.9f, 0.3f));
    return finalized(std::move(s), "one-triangle");
}

Scene icosphere(int subdivisions, Vec3 center, float radius) {
    const float t = (1.0f + std::sqrt(5.0f)) / 2.0f;
    std::vector<Vec3> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                           {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
    std::vector<std::array<std::uint32_t, 3>> f = {
        {0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4}, {11, 10, 2},
        {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8}, {3, 8, 9}, {4, 9, 5},
        {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
    for (int s = 0; s < subdivisions; ++s) {
        std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> mid;  // one vertex per edge
        auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
            const auto key = std::minmax(a, b);
            auto it = mid.find(key);
            if (it != mid.end()) return it->second;
            v.push_back((v[a] + v[b]) * 0.5f);
            return mid[key] = std::uint32_t(v.size() - 1);
        };
        std::vector<std::array<std::uint32_t, 3>> next;
        for (const auto& tri : f) {
            const std::uint32_t ab = midpoint(tri[0], tri[1]), bc = midpoint(tri[1], tri[2]), ca = midpoint(tri[2], tri[0]);
            next.push_back({tri[0], ab, ca});
            next.push_back({tri[1], bc, ab});
            next.push_back({tri[2], ca, bc});
            next.push_back({ab, bc, ca});
        }
        f = std::move(next);
    }
    Scene scene;
    for (Vec3 p : v) scene.vertices.push_back(center + normalize(p) * radius);
    for (const auto& tri : f) scene.indices.insert(scene.indices.end(), tri.begin(), tri.end());
    return finalized(std::move(scene), "icosphere");
}

Scene uv_sphere(Vec3 center, float radius, int stacks, int slices) {
    Scene s;
    s.vertices.push_back(center + Vec3(0, radius, 0));
    for (int i = 1; i < stacks; ++i) {
        const float phi = 3.14159265f * float(i) / float(stacks);
        for (int j = 0; j < slices; ++j) {
            const float theta = 2.0f * 3.14159265f * float(j) / float(slices);
            s.vertices.push_back(center + Vec3(std::sin(phi) * std::cos(theta), std::cos(phi),
                                               std::sin(phi) * std::sin(theta)) * radius);
        }
    }
    s.vertices.push_back(center - Vec3(0, radius, 0));
    auto ring = [&](int i, int j) { return 1 + std::uint32_t((i - 1) * slices + (j % slices)); };
    const std::uint32_t top = 0, bottom = std::uint32_t(s.vertices.size() - 1);
    for (int j = 0; j < slices; ++j) {
        s.indices.insert(s.indices.end(), {top, ring(1, j + 1), ring(1, j)});
        s.indices.insert(s.indices.end(), {bottom, ring(stacks - 1, j), ring(stacks - 1, j + 1)});
        for (int i = 1; i + 1 < stacks; ++i) {
            s.indices.insert(s.indices.end(), {ring(i, j), ring(i, j + 1), ring(i + 1, j)});
            s.indices.insert(s.indices.end(), {ring(i, j + 1), ring(i + 1, j + 1), ring(i + 1, j)});
        }
    }
    return finalized(std::move(s), "uv-sphere");
}

Scene subdivided_cube(int n, Vec3 lo, Vec3 hi) {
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

Scene with_geometry_on_planes(const Scene& frame, std::uint32_t seed, const std::vector<float> (&planes)[3],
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

std::vector<Ray> random_rays(std::uint32_t seed, int count) {
    std::mt19937 rng(seed);
    std::vector<Ray> rays;
    for (int i = 0; i < count; ++i) {
        const Vec3 o = random_point(rng, Vec3(-0.5f), Vec3(1.5f));
        rays.push_back({o, 0.0f, random_direction(rng)});
    }
    return rays;
}

std::vector<Ray> aimed_rays(const Scene& scene, std::uint32_t seed, int count) {
    std::mt19937 rng(seed);
    const float reach = std::max(scene.bounds.diagonal(), 1e-3f);
    std::vector<Ray> rays;
    for (int i = 0; i < count; ++i) {
        const Vec3 target = random_point(rng, scene.bounds.lo, scene.bounds.hi);
        const Vec3 o = target - random_direction(rng) * (reach * 1.5f);
        rays.push_back({o, 0.0f, normalize(target - o)});
    }
    return rays;
}

std::vector<Ray> rays_from_inside(std::uint32_t seed, int count, Vec3 lo, Vec3 hi) {
    std::mt19937 rng(seed);
    std::vector<Ray> rays;
    for (int i = 0; i < count; ++i) {
        const Vec3 o = random_point(rng, lo, hi);
        rays.push_back({o, 0.0f, random_direction(rng)});
    }
    return rays;
}

std::vector<Ray> adversarial_rays(const Scene& scene, std::uint32_t seed, const std::vector<Vec3>& corners,
                                  int random_count) {
    std::mt19937 rng(seed);
    std::vector<Ray> rays;
    const Aabb b = scene.bounds.is_empty() ? kCentredCube : scene.bounds;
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

}  // namespace lsb::testing
