#include "harness/calibration_workloads.h"

#include <fmt/format.h>

#include <cmath>
#include <tuple>
#include <utility>

#include "core/splitmix.h"

namespace lsb {
namespace {

/// Uniform floats, points and directions from splitmix64 (core/splitmix.h).
class Random : public SplitMix64 {
public:
    using SplitMix64::SplitMix64;
    float uniform(float lo = 0.0f, float hi = 1.0f) { return lo + (hi - lo) * float(next() >> 40) * 0x1p-24f; }
    Vec3 point(float lo, float hi) { return {uniform(lo, hi), uniform(lo, hi), uniform(lo, hi)}; }
    Vec3 direction() {
        for (;;) {
            const Vec3 d = point(-1.0f, 1.0f);
            const float l = dot(d, d);
            if (l > 1e-4f && l <= 1.0f) return d * (1.0f / std::sqrt(l));
        }
    }
};

void add_triangle(Scene& s, Vec3 a, Vec3 b, Vec3 c) {
    const auto base = std::uint32_t(s.vertices.size());
    s.vertices.insert(s.vertices.end(), {a, b, c});
    s.indices.insert(s.indices.end(), {base, base + 1, base + 2});
}

/// A tiny triangle at `at`, of edge `size`, in a random orientation.
void add_tiny_triangle(Scene& s, Random& rng, Vec3 at, float size) {
    add_triangle(s, at, at + rng.direction() * size, at + rng.direction() * size);
}

Scene finished(Scene s, const std::string& name) {
    // Two tiny triangles at the corners: the bounds, hence every root box, are [0,1]^3.
    add_triangle(s, Vec3(0.0f), Vec3(0.01f, 0.0f, 0.0f), Vec3(0.0f, 0.01f, 0.0f));
    add_triangle(s, Vec3(1.0f), Vec3(0.99f, 1.0f, 1.0f), Vec3(1.0f, 0.99f, 1.0f));
    s.name = name;
    s.finalize();
    return s;
}

/// `count` tiny triangles anywhere in the box.
Scene scatter(std::uint64_t seed, int count, float size) {
    Scene s;
    Random rng(seed);
    for (int i = 0; i < count; ++i) add_tiny_triangle(s, rng, rng.point(size, 1.0f - size), size);
    return finished(std::move(s), "scatter " + std::to_string(count));
}

/// In every cell of an n^3 grid, `k` primitives in the cell's lower corner (tenth of a cell):
/// a ray through the cell reaches them in its leaf but almost never hits one.
Scene clutter(int n, int k, bool spheres) {
    Scene s;
    Random rng(7);
    const float cell = 1.0f / float(n), size = 0.1f * cell;
    for (int z = 0; z < n; ++z)
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x)
                for (int i = 0; i < k; ++i) {
                    const Vec3 at = Vec3(float(x), float(y), float(z)) * cell + rng.point(0.01f, 0.9f) * size;
                    if (spheres) s.spheres.push_back({at, 0.2f * size});
                    else add_tiny_triangle(s, rng, at, size);
                }
    return finished(std::move(s), "clutter " + std::to_string(k) + (spheres ? " spheres" : " triangles"));
}

/// `k` primitives every ray up the z axis crosses in the bottom cells: horizontal triangles
/// over the whole square just above z = 0, or spheres around the box's centre.
Scene stack(int k, bool spheres) {
    Scene s;
    for (int i = 0; i < k; ++i) {
        const float f = float(i + 1) / float(k + 1);
        if (spheres) s.spheres.push_back({Vec3(0.5f, 0.5f, 0.5f + 0.01f * f), 0.45f + 0.04f * f});
        else add_triangle(s, Vec3(0.0f, 0.0f, 0.2f * f), Vec3(2.0f, 0.0f, 0.2f * f), Vec3(0.0f, 2.0f, 0.2f * f));
    }
    return finished(std::move(s), "stack " + std::to_string(k) + (spheres ? " spheres" : " triangles"));
}

/// Rays from outside the box through a random point of its centre: the walk crosses the box.
std::vector<Ray> crossing_rays(std::uint64_t seed, int count) {
    Random rng(seed);
    std::vector<Ray> rays;
    for (int i = 0; i < count; ++i) {
        const Vec3 target = rng.point(0.3f, 0.7f), org = Vec3(0.5f) + rng.direction() * 1.5f;
        rays.push_back({org, 0.0f, normalize(target - org), 10.0f});
    }
    return rays;
}

/// Rays up through the bottom of the box at random (x, y) near the centre, slightly tilted.
std::vector<Ray> up_rays(std::uint64_t seed, int count) {
    Random rng(seed);
    std::vector<Ray> rays;
    for (int i = 0; i < count; ++i) {
        const Vec3 org(rng.uniform(0.35f, 0.65f), rng.uniform(0.35f, 0.65f), -0.5f);
        rays.push_back({org, 0.0f, normalize(Vec3(rng.uniform(-0.05f, 0.05f), rng.uniform(-0.05f, 0.05f), 1.0f)), 10.0f});
    }
    return rays;
}

/// A camera's rays from outside the box through a 128 x 64 grid over it, in scanline order
/// (neighbours read the same lines) or, `shuffled`, in a fixed random order (each ray reads
/// lines the previous ones did not): the same walks, only the caches differ.
std::vector<Ray> camera_rays(bool shuffled) {
    std::vector<Ray> rays;
    const Vec3 eye(0.5f, 0.5f, -1.5f);
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 128; ++x) {
            const Vec3 target(0.05f + 0.9f * (float(x) + 0.5f) / 128.0f, 0.05f + 0.9f * (float(y) + 0.5f) / 64.0f, 1.0f);
            rays.push_back({eye, 0.0f, normalize(target - eye), 10.0f});
        }
    if (shuffled) {
        Random rng(99);
        for (std::size_t i = rays.size() - 1; i > 0; --i) std::swap(rays[i], rays[std::size_t(rng.next() % (i + 1))]);
    }
    return rays;
}

/// Rays from random points of the box in random directions: every ray reads other lines.
std::vector<Ray> random_rays(std::uint64_t seed, int count) {
    Random rng(seed);
    std::vector<Ray> rays;
    for (int i = 0; i < count; ++i) rays.push_back({rng.point(0.0f, 1.0f), 0.0f, rng.direction(), 10.0f});
    return rays;
}

std::string tree(int n, int d, int leaf, bool linespace = false) {
    return fmt::format("{}:N={},d={},leaf={}", linespace ? "linespace" : "ntree", n, d, leaf);
}

}  // namespace

std::vector<Scene> calibration_scenes() {
    std::vector<Scene> scenes;
    scenes.push_back(finished(Scene{}, "corners"));                    // 0
    scenes.push_back(scatter(3, 3000, 0.004f));                        // 1
    for (int k : {1, 8, 24}) scenes.push_back(clutter(8, k, false));   // 2, 3, 4
    for (int k : {1, 16}) scenes.push_back(clutter(8, k, true));       // 5, 6
    for (int k : {8, 32}) scenes.push_back(stack(k, false));           // 7, 8
    for (int k : {8, 32}) scenes.push_back(stack(k, true));            // 9, 10
    scenes.push_back(scatter(5, 40000, 0.01f));                        // 11: about 3 MiB of tree
    scenes.push_back(scatter(11, 1500000, 0.004f));                    // 12: about 150 MiB
    return scenes;
}

// long by design: the table of workloads, one line each
std::vector<CalibrationWorkload> calibration_workloads() {
    const int rays = 8192;
    std::vector<CalibrationWorkload> w;
    for (int n : {4, 8, 12, 16}) w.push_back({"empty cells N=" + std::to_string(n), 0, tree(n, 1, 8), crossing_rays(1, rays)});
    for (int n : {8, 16}) w.push_back({"root lookup N=" + std::to_string(n), 0, tree(n, 1, 8, true), crossing_rays(2, rays)});
    w.push_back({"node walks N=4 d=3", 1, tree(4, 3, 1), crossing_rays(3, rays)});
    w.push_back({"node walks N=8 d=2", 1, tree(8, 2, 1), crossing_rays(4, rays)});
    w.push_back({"node walks N=2 d=6", 1, tree(2, 6, 1), crossing_rays(5, rays)});
    w.push_back({"lookups N=4 d=3", 1, tree(4, 3, 1, true), crossing_rays(3, rays)});
    w.push_back({"lookups N=8 d=2", 1, tree(8, 2, 1, true), crossing_rays(4, rays)});
    w.push_back({"leaves of 1 triangle", 2, tree(8, 1, 64), crossing_rays(6, rays)});
    w.push_back({"leaves of 8 triangles", 3, tree(8, 1, 64), crossing_rays(7, rays)});
    w.push_back({"leaves of 24 triangles", 4, tree(8, 1, 64), crossing_rays(8, rays)});
    w.push_back({"leaves of 1 sphere", 5, tree(8, 1, 64), crossing_rays(9, rays)});
    w.push_back({"leaves of 16 spheres", 6, tree(8, 1, 64), crossing_rays(10, rays)});
    w.push_back({"shadows through leaves of 8", 3, tree(8, 1, 64), crossing_rays(11, rays), true});
    w.push_back({"8 triangles hit", 7, tree(4, 1, 64), up_rays(12, rays)});
    w.push_back({"32 triangles hit", 8, tree(4, 1, 64), up_rays(13, rays)});
    w.push_back({"8 spheres hit", 9, tree(4, 1, 64), up_rays(14, rays)});
    w.push_back({"32 spheres hit", 10, tree(4, 1, 64), up_rays(15, rays)});
    w.push_back({"random rays, 3 MiB tree", 11, tree(16, 2, 8), random_rays(16, rays)});
    w.push_back({"random rays, 150 MiB tree", 12, tree(16, 3, 8), random_rays(17, rays)});
    // The same camera rays in scanline and in shuffled order: the difference is the caches'.
    for (const auto& [name, scene, spec] : {std::tuple{"300 KiB", 1, tree(8, 2, 8)}, std::tuple{"3 MiB", 11, tree(16, 2, 8)},
                                            std::tuple{"150 MiB", 12, tree(16, 3, 8)}})
        for (bool shuffled : {false, true})
            w.push_back({std::string("camera rays ") + (shuffled ? "shuffled, " : "in order, ") + name + " tree", scene, spec,
                         camera_rays(shuffled)});
    return w;
}

}  // namespace lsb
