// The N-tree tests' cases (ntree_cases.h).
#include "tests/support/ntree_cases.h"

#include <stdexcept>

#include "linespace/ntree_builder.h"
#include "linespace/ntree_node.h"
#include "tests/support/test_scenes.h"

namespace lsb::testing {

float uniform(Rng& rng, float lo, float hi) { return std::uniform_real_distribution<float>(lo, hi)(rng); }

namespace {

Vec3 uniform_in(Rng& rng, const Aabb& b) {
    return {uniform(rng, b.lo.x, b.hi.x), uniform(rng, b.lo.y, b.hi.y), uniform(rng, b.lo.z, b.hi.z)};
}
/// A random vector in the unit ball, not too short: directions of every length.
Vec3 random_vector(Rng& rng) {
    for (;;) {
        const Vec3 d(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1));
        if (dot(d, d) > 1e-4f && dot(d, d) <= 1.0f) return d;
    }
}

/// Child-cell planes of the root at depth 1 and 2 along an axis, with the builder's floats.
std::vector<float> cell_planes(const Aabb& root, int axis, int n) {
    std::vector<float> planes;
    for (int k = 0; k <= n; ++k) planes.push_back(split_coordinate(root.lo[axis], root.hi[axis], k, n));
    for (int k = 0; k < n; k += 2) {
        const float lo = planes[k], hi = planes[k + 1];
        for (int j = 1; j < n; ++j) planes.push_back(split_coordinate(lo, hi, j, n));
    }
    return planes;
}

/// Rays of every kind the traversal must handle, for a scene and the root box of N.
std::vector<Ray> make_rays(const Scene& scene, Rng& rng, int count) {
    std::vector<Ray> rays;
    if (scene.bounds.is_empty()) {
        for (int i = 0; i < count; ++i) rays.push_back({Vec3(uniform(rng, -1, 1)), 0.0f, random_vector(rng)});
        return rays;
    }
    const Aabb root = ntree_root_box(scene.bounds);
    const float diag = root.diagonal();
    const Vec3 center = root.center();
    auto pick = [&](const std::vector<float>& v) { return v[std::uniform_int_distribution<std::size_t>(0, v.size() - 1)(rng)]; };
    std::vector<float> planes[3];
    for (int a = 0; a < 3; ++a) {
        for (int n : {2, 3, 4, 7}) {
            const auto p = cell_planes(root, a, n);
            planes[a].insert(planes[a].end(), p.begin(), p.end());
        }
    }
    for (int i = 0; i < count; ++i) {
        Ray r;
        const int kind = i % 6;
        if (kind == 0) {  // from outside towards the scene
            r.org = center + normalize(random_vector(rng)) * diag * uniform(rng, 0.6f, 2.0f);
            r.dir = uniform_in(rng, scene.bounds) - r.org;
        } else if (kind == 1) {  // from inside the root
            r.org = uniform_in(rng, root);
            r.dir = random_vector(rng);
        } else if (kind == 2) {  // on the root boundary: a face, an edge or a corner
            r.org = uniform_in(rng, root);
            const int fixed = 1 + i % 3;
            for (int k = 0; k < fixed; ++k) {
                const int a = (i / 3 + k) % 3;
                r.org[a] = (rng() & 1) ? root.lo[a] : root.hi[a];
            }
            r.dir = random_vector(rng);
        } else if (kind == 3) {  // on child-cell planes of the first two levels
            r.org = uniform_in(rng, root);
            for (int a = 0; a < 3; ++a)
                if (rng() % 3 != 0) r.org[a] = pick(planes[a]);
            r.dir = random_vector(rng);
        } else {  // axis-parallel, often inside a cell plane
            r.org = (kind == 4) ? uniform_in(rng, root) : center + normalize(random_vector(rng)) * diag;
            for (int a = 0; a < 3; ++a)
                if (rng() % 2 == 0) r.org[a] = pick(planes[a]);
            const int zeros = 1 + int(rng() % 2);
            r.dir = (kind == 4) ? random_vector(rng) : center - r.org + random_vector(rng) * (0.2f * diag);
            for (int k = 0; k < zeros; ++k) r.dir[(i + k) % 3] = 0.0f;
            if (r.dir.x == 0 && r.dir.y == 0 && r.dir.z == 0) r.dir.x = 1.0f;
        }
        if (rng() % 4 == 0) r.tnear = uniform(rng, 0.0f, 0.5f * diag / length(r.dir));
        if (rng() % 4 == 0) r.tfar = r.tnear + uniform(rng, 0.0f, diag / length(r.dir));
        rays.push_back(r);
    }
    return rays;
}

std::vector<NTreeCase> make_cases() {
    std::vector<NTreeCase> cases;
    Rng rng(2016);
    {
        NTreeCase c;
        c.name = "soup";
        c.scene = triangle_soup(1, 400, 0.15f);
        cases.push_back(std::move(c));
    }
    {
        NTreeCase c;
        c.name = "closed mesh";
        c.scene = uv_sphere(Vec3(0.1f, -0.2f, 0.05f), 0.9f, 12, 16);
        append(c.scene, triangle_soup(2, 40, 0.1f, {Vec3(-0.3f), Vec3(0.3f)}));
        c.rays_from_inside_must_hit = true;
        cases.push_back(std::move(c));
    }
    {
        NTreeCase c;
        c.name = "triangles and spheres";
        c.scene = triangle_soup(3, 150, 0.2f);
        append(c.scene, random_spheres(9, 120, 0.15f));
        cases.push_back(std::move(c));
    }
    {
        NTreeCase c;
        c.name = "clusters";  // dense corners, empty middle: where the line space skips
        c.scene = triangle_soup(4, 150, 0.03f, {Vec3(-1), Vec3(-0.8f)});
        append(c.scene, triangle_soup(5, 150, 0.03f, {Vec3(0.8f), Vec3(1)}));
        append(c.scene, triangle_soup(6, 30, 0.03f, {Vec3(0.8f, -1, -1), Vec3(1, -0.8f, -0.8f)}));
        for (int i = 0; i < 20; ++i) c.scene.spheres.push_back({uniform_in(rng, {Vec3(-1, 0.8f, 0.8f), Vec3(-0.8f, 1, 1)}), 0.02f});
        cases.push_back(std::move(c));
    }
    {
        NTreeCase c;
        c.name = "flat";  // zero extent along z
        for (int i = 0; i < 200; ++i) {
            const Vec3 p(uniform(rng, -1, 1), uniform(rng, -1, 1), 0.25f);
            add_triangle(c.scene, p, p + Vec3(uniform(rng, -0.2f, 0.2f), uniform(rng, -0.2f, 0.2f), 0),
                         p + Vec3(uniform(rng, -0.2f, 0.2f), uniform(rng, -0.2f, 0.2f), 0));
        }
        cases.push_back(std::move(c));
    }
    {
        NTreeCase c;
        c.name = "far from the origin";  // two clusters in opposite corners of [1000, 1001]^3
        c.scene = triangle_soup(7, 100, 0.05f, {Vec3(1000.0f), Vec3(1000.3f)});
        append(c.scene, triangle_soup(8, 100, 0.05f, {Vec3(1000.7f), Vec3(1001.0f)}));
        cases.push_back(std::move(c));
    }
    {
        NTreeCase c;
        c.name = "one triangle";
        add_triangle(c.scene, Vec3(-0.5f, -0.4f, 0.1f), Vec3(0.6f, -0.3f, 0.2f), Vec3(0.0f, 0.7f, -0.1f));
        cases.push_back(std::move(c));
    }
    {
        NTreeCase c;
        c.name = "degenerate only";
        add_triangle(c.scene, Vec3(0), Vec3(1, 0, 0), Vec3(2, 0, 0));
        cases.push_back(std::move(c));
    }
    cases.emplace_back();
    cases.back().name = "empty";
    for (NTreeCase& c : cases) {
        c.scene.name = c.name;
        c.scene.finalize();
        if (c.rays_from_inside_must_hit) {
            for (int i = 0; i < 300; ++i)
                c.rays.push_back({Vec3(0.1f, -0.2f, 0.05f) + random_vector(rng) * 0.3f, 0.0f, random_vector(rng)});
            c.inside_rays = c.rays.size();
        }
        const auto more = make_rays(c.scene, rng, 1200);
        c.rays.insert(c.rays.end(), more.begin(), more.end());
    }
    return cases;
}

}  // namespace

const std::vector<NTreeCase>& ntree_cases() {
    static const std::vector<NTreeCase> all = make_cases();
    return all;
}

const NTreeCase& ntree_case(const std::string& name) {
    for (const NTreeCase& c : ntree_cases())
        if (c.name == name) return c;
    throw std::invalid_argument("ntree_cases: no case '" + name + "'");
}

}  // namespace lsb::testing
