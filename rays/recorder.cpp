#include "rays/recorder.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>

#include "core/primitive.h"

namespace lsb {

Vec3 hit_point(const Scene& scene, const Ray& ray, const Hit& hit) {
    const Vec3 p = ray.org + ray.dir * hit.t;
    if (!scene.is_sphere(hit.prim)) return p;
    const Sphere& s = scene.sphere(hit.prim);
    return s.center + normalize(p - s.center) * s.radius;
}

float scene_magnitude(const Aabb& bounds) {
    if (bounds.is_empty()) return 0.0f;
    return std::max(max_component(max(abs(bounds.lo), abs(bounds.hi))), bounds.diagonal());
}

Vec3 offset_origin(Vec3 p, Vec3 n, float scene_magnitude) {
    constexpr float kOrigin = 1.0f / 32.0f, kFloatScale = 1.0f / 65536.0f, kIntScale = 256.0f;
    // 1 for every scene of magnitude 1/32 and up (the five bundled ones): their constants as
    // published. A point scene (magnitude 0) keeps them too.
    const float s = scene_magnitude > 0.0f ? std::min(1.0f, scene_magnitude / kOrigin) : 1.0f;
    Vec3 out;
    for (int a = 0; a < 3; ++a) {
        const int of = int(kIntScale * n[a]);
        const std::int32_t bits = std::bit_cast<std::int32_t>(p[a]);
        const float moved = std::bit_cast<float>(bits + (p[a] < 0.0f ? -of : of));
        out[a] = std::fabs(p[a]) < kOrigin * s ? p[a] + kFloatScale * s * n[a] : moved;
    }
    return out;
}

std::vector<RayBatch> record_workload(const Scene& scene, const ClosestTracer& trace, const RecordConfig& config) {
    const Camera& cam = scene.views.at(std::size_t(config.view));
    const int res = config.resolution;
    const std::size_t lights = std::min<std::size_t>(std::size_t(config.lights), scene.lights.size());
    auto make_batch = [&](BatchKind kind) {
        RayBatch b;
        b.kind = kind;
        b.scene_hash = scene.hash;
        b.view = std::uint32_t(config.view);
        b.resolution = std::uint32_t(res);
        return b;
    };

    const float magnitude = scene_magnitude(scene.bounds);
    std::vector<RayBatch> out;
    RayBatch current = make_batch(BatchKind::primary);
    current.rays.reserve(std::size_t(res) * std::size_t(res));
    for (int y = 0; y < res; ++y)
        for (int x = 0; x < res; ++x) current.rays.push_back(cam.primary_ray(x, y, res));

    RayBatch shadow = make_batch(BatchKind::shadow);
    std::vector<Hit> hits;
    for (int bounce = 0;; ++bounce) {
        hits.assign(current.rays.size(), Hit{});
        trace(current.rays, hits);
        const bool reflect = bounce < config.bounces;
        RayBatch next = make_batch(bounce_kind(bounce + 1 <= kMaxBounces ? bounce + 1 : kMaxBounces));
        for (std::size_t i = 0; i < hits.size(); ++i) {
            if (!hits[i].found()) continue;
            const Ray& in = current.rays[i];
            const Vec3 p = hit_point(scene, in, hits[i]);
            Vec3 n = geometric_normal(scene, hits[i].prim, p);
            if (dot(n, in.dir) > 0.0f) n = -n;  // the side the ray came from
            if (!is_finite(n)) continue;        // cannot happen for a hit; keeps garbage out
            const Vec3 org = offset_origin(p, n, magnitude);
            for (std::size_t l = 0; l < lights; ++l) {
                const Vec3 to_light = scene.lights[l] - org;
                if (dot(to_light, n) <= 0.0f) continue;
                const float dist = length(to_light);
                shadow.rays.push_back({org, 0.0f, to_light / dist, dist});
            }
            if (reflect) {
                const Vec3 d = normalize(in.dir);
                next.rays.push_back({org, 0.0f, normalize(d - n * (2.0f * dot(d, n))),
                                     std::numeric_limits<float>::infinity()});
            }
        }
        out.push_back(std::move(current));
        if (!reflect) break;
        current = std::move(next);
    }
    out.push_back(std::move(shadow));
    return out;
}

}  // namespace lsb
