#include "tests/support/test_scenes.h"

#include <array>
#include <cmath>
#include <map>

namespace lsb::test_scenes {

Scene icosphere(int subdivisions, Vec3 center, float radius) {
    const float t = (1.0f + std::sqrt(5.0f)) / 2.0f;
    std::vector<Vec3> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                           {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
    std::vector<std::array<std::uint32_t, 3>> f = {
        {0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4}, {11, 10, 2},
        {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8}, {3, 8, 9}, {4, 9, 5},
        {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
    for (int s = 0; s < subdivisions; ++s) {
        std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> mid;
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
    scene.name = "icosphere";
    for (Vec3 p : v) scene.vertices.push_back(center + normalize(p) * radius);
    for (const auto& tri : f) scene.indices.insert(scene.indices.end(), tri.begin(), tri.end());
    scene.finalize();
    return scene;
}

Scene triangle_soup(int count, float size, std::uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 1.0f), e(-size, size);
    Scene scene;
    scene.name = "soup";
    for (int i = 0; i < count; ++i) {
        const Vec3 c(u(rng), u(rng), u(rng));
        for (int k = 0; k < 3; ++k) {
            scene.vertices.push_back(c + Vec3(e(rng), e(rng), e(rng)));
            scene.indices.push_back(std::uint32_t(scene.vertices.size() - 1));
        }
    }
    scene.finalize();
    return scene;
}

void add_random_spheres(Scene& scene, int count, float max_radius, std::uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    for (int i = 0; i < count; ++i) scene.spheres.push_back({{u(rng), u(rng), u(rng)}, max_radius * (0.1f + 0.9f * u(rng))});
    scene.finalize();
}

static Vec3 random_direction(std::mt19937& rng) {
    std::normal_distribution<float> n(0.0f, 1.0f);
    Vec3 d;
    do d = Vec3(n(rng), n(rng), n(rng));
    while (dot(d, d) < 1e-6f);
    return normalize(d);
}

std::vector<Ray> random_rays(int count, std::uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-0.5f, 1.5f);
    std::vector<Ray> rays(static_cast<std::size_t>(count));
    for (Ray& r : rays) {
        r.org = Vec3(u(rng), u(rng), u(rng));
        r.dir = random_direction(rng);
    }
    return rays;
}

std::vector<Ray> aimed_rays(const Scene& scene, int count, std::uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    const Vec3 lo = scene.bounds.lo, ext = scene.bounds.extent();
    const float reach = std::max(scene.bounds.diagonal(), 1e-3f);
    std::vector<Ray> rays(static_cast<std::size_t>(count));
    for (Ray& r : rays) {
        const Vec3 target = lo + ext * Vec3(u(rng), u(rng), u(rng));
        r.org = target - random_direction(rng) * (reach * 1.5f);
        r.dir = normalize(target - r.org);
    }
    return rays;
}

}  // namespace lsb::test_scenes
