#include "rays/recorder.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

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

std::optional<Workload> parse_workload(const std::string& name) {
    if (name == "paper") return Workload::paper;
    if (name == "diffuse") return Workload::diffuse;
    if (name == "all") return Workload::all;
    return std::nullopt;
}

std::pair<float, float> random_pair(std::uint32_t seed, std::uint32_t stream, std::uint64_t index, std::uint32_t sample) {
    auto mix = [](std::uint64_t z) {  // splitmix64's finaliser
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        return z ^ (z >> 31);
    };
    const std::uint64_t key = mix(mix(mix(std::uint64_t(seed) << 32 | stream) ^ index) ^ sample);
    // 24 bits each: exactly representable floats in [0, 1).
    return {float(key >> 40) * 0x1p-24f, float((key >> 16) & 0xffffffu) * 0x1p-24f};
}

Vec3 cosine_direction(Vec3 n, float u1, float u2) {
    // An orthonormal basis around n (Duff et al., "Building an orthonormal basis, revisited").
    const float sign = std::copysign(1.0f, n.z);
    const float a = -1.0f / (sign + n.z), b = n.x * n.y * a;
    const Vec3 t(1.0f + sign * n.x * n.x * a, sign * b, -sign * n.x);
    const Vec3 bt(b, sign + n.y * n.y * a, -n.y);
    const float r = std::sqrt(u1), phi = 6.28318530717958647692f * u2;
    const Vec3 d = t * (r * std::cos(phi)) + bt * (r * std::sin(phi)) + n * std::sqrt(std::max(0.0f, 1.0f - u1));
    return normalize(d);
}

namespace {

/// Where a path continues from a hit: the surface point and its normal on the incoming side.
struct SurfaceHit {
    Vec3 org;  ///< offset off the surface along n
    Vec3 n;
};
std::optional<SurfaceHit> surface_hit(const Scene& scene, const Ray& in, const Hit& hit) {
    if (!hit.found()) return std::nullopt;
    const Vec3 p = hit_point(scene, in, hit);
    Vec3 n = geometric_normal(scene, hit.prim, p);
    if (dot(n, in.dir) > 0.0f) n = -n;  // the side the ray came from
    if (!is_finite(n)) return std::nullopt;  // cannot happen for a hit; keeps garbage out
    return SurfaceHit{offset_origin(p, n, scene_magnitude(scene.bounds)), n};
}

/// Batch streams of the generator, one per kind of random choice.
constexpr std::uint32_t kStreamDiffuse = 1, kStreamAo = 2, kStreamRandomOrigin = 3, kStreamRandomDir = 4;

/// A batch of `kind` without rays: its header as the recording configures it.
RayBatch empty_batch(const Scene& scene, const RecordConfig& config, BatchKind kind) {
    RayBatch b;
    b.kind = kind;
    b.scene_hash = scene.hash;
    b.view = std::uint32_t(config.view);
    b.resolution = std::uint32_t(config.resolution);
    b.params.seed = config.seed;
    if (is_paper_kind(kind)) b.params.bounces = std::uint32_t(config.bounces);
    else b.params.bounces = std::uint32_t(config.diffuse_bounces);
    if (kind == BatchKind::ao) {
        b.params.ao_rays = std::uint32_t(config.ao_rays);
        b.params.ao_distance = config.ao_distance;
    }
    return b;
}

/// One camera ray per pixel of the view, row by row.
RayBatch primary_batch(const Scene& scene, const RecordConfig& config) {
    const Camera& cam = scene.views.at(std::size_t(config.view));
    const int res = config.resolution;
    RayBatch primary = empty_batch(scene, config, BatchKind::primary);
    primary.rays.reserve(std::size_t(res) * std::size_t(res));
    primary.pixels.reserve(primary.rays.capacity());
    for (int y = 0; y < res; ++y)
        for (int x = 0; x < res; ++x) {
            primary.rays.push_back(cam.primary_ray(x, y, res));
            primary.pixels.push_back({std::uint32_t(y) * std::uint32_t(res) + std::uint32_t(x), 0});
        }
    return primary;
}

/// The paper's workload: the primary rays, then their mirror bounces bounce1..B, and one
/// shadow batch from every hit of them towards each light.
std::vector<RayBatch> record_paper(const Scene& scene, const ClosestTracer& trace, const RecordConfig& config,
                                   const RayBatch& primary, const std::vector<Hit>& primary_hits) {
    const std::size_t lights = std::min<std::size_t>(std::size_t(config.lights), scene.lights.size());
    std::vector<RayBatch> out;
    RayBatch shadow = empty_batch(scene, config, BatchKind::shadow);
    RayBatch current = primary;
    std::vector<Hit> hits = primary_hits;
    for (int bounce = 0;; ++bounce) {
        const bool reflect = bounce < config.bounces;
        RayBatch next = empty_batch(scene, config, bounce_kind(bounce + 1 <= kMaxBounces ? bounce + 1 : kMaxBounces));
        for (std::size_t i = 0; i < hits.size(); ++i) {
            const Ray& in = current.rays[i];
            const auto s = surface_hit(scene, in, hits[i]);
            if (!s) continue;
            for (std::size_t l = 0; l < lights; ++l) {
                const Vec3 to_light = scene.lights[l] - s->org;
                if (dot(to_light, s->n) <= 0.0f) continue;
                const float dist = length(to_light);
                shadow.rays.push_back({s->org, 0.0f, to_light / dist, dist});
                shadow.pixels.push_back({current.pixels[i].pixel, std::uint32_t(bounce) + 1});
            }
            if (reflect) {
                const Vec3 d = normalize(in.dir);
                next.rays.push_back({s->org, 0.0f, normalize(d - s->n * (2.0f * dot(d, s->n))),
                                     std::numeric_limits<float>::infinity()});
                next.pixels.push_back({current.pixels[i].pixel, std::uint32_t(bounce) + 1});
            }
        }
        out.push_back(std::move(current));
        if (!reflect) break;
        current = std::move(next);
        hits.assign(current.rays.size(), Hit{});
        trace(current.rays, hits);
    }
    out.push_back(std::move(shadow));
    return out;
}

/// Diffuse paths diffuse1..D from the primary hits: every ray remembers its pixel, the key of
/// its random numbers.
std::vector<RayBatch> record_diffuse_paths(const Scene& scene, const ClosestTracer& trace, const RecordConfig& config,
                                           const RayBatch& primary, const std::vector<Hit>& primary_hits) {
    std::vector<std::uint32_t> pixel(primary.rays.size());
    for (std::uint32_t i = 0; i < pixel.size(); ++i) pixel[i] = i;
    const RayBatch* from = &primary;
    std::vector<Hit> hits = primary_hits;
    std::vector<RayBatch> paths;
    for (int bounce = 1; bounce <= config.diffuse_bounces; ++bounce) {
        RayBatch next = empty_batch(scene, config, diffuse_kind(bounce));
        std::vector<std::uint32_t> next_pixel;
        for (std::size_t i = 0; i < hits.size(); ++i) {
            const auto s = surface_hit(scene, from->rays[i], hits[i]);
            if (!s) continue;
            const auto [u1, u2] = random_pair(config.seed, kStreamDiffuse + 16u * std::uint32_t(bounce), pixel[i], 0);
            next.rays.push_back({s->org, 0.0f, cosine_direction(s->n, u1, u2), std::numeric_limits<float>::infinity()});
            next.pixels.push_back({pixel[i], std::uint32_t(bounce)});
            next_pixel.push_back(pixel[i]);
        }
        paths.push_back(std::move(next));
        pixel = std::move(next_pixel);
        from = &paths.back();
        if (bounce < config.diffuse_bounces) {
            hits.assign(from->rays.size(), Hit{});
            trace(from->rays, hits);
        }
    }
    return paths;
}

/// Ambient-occlusion rays: ao_rays cosine-distributed rays per primary hit, of a length
/// relative to the scene's diagonal.
RayBatch record_ao(const Scene& scene, const RecordConfig& config, const RayBatch& primary,
                   const std::vector<Hit>& primary_hits) {
    RayBatch ao = empty_batch(scene, config, BatchKind::ao);
    const float ao_tfar = config.ao_distance * std::max(scene.bounds.diagonal(), 1e-30f);
    for (std::size_t i = 0; i < primary_hits.size(); ++i) {
        const auto s = surface_hit(scene, primary.rays[i], primary_hits[i]);
        if (!s) continue;
        for (int k = 0; k < config.ao_rays; ++k) {
            const auto [u1, u2] = random_pair(config.seed, kStreamAo, i, std::uint32_t(k));
            ao.rays.push_back({s->org, 0.0f, cosine_direction(s->n, u1, u2), ao_tfar});
            ao.pixels.push_back({std::uint32_t(i), 1});
        }
    }
    return ao;
}

/// One ray per pixel from a uniform point of the scene's box in a uniform direction.
RayBatch record_random(const Scene& scene, const RecordConfig& config) {
    const int res = config.resolution;
    RayBatch random = empty_batch(scene, config, BatchKind::random);
    const Aabb box = scene.bounds.is_empty() ? Aabb{Vec3(-1.0f), Vec3(1.0f)} : scene.bounds;
    for (std::uint64_t i = 0; i < std::uint64_t(res) * std::uint64_t(res); ++i) {
        const auto [a, b] = random_pair(config.seed, kStreamRandomOrigin, i, 0);
        const auto [c, d] = random_pair(config.seed, kStreamRandomOrigin, i, 1);
        const auto [e, f] = random_pair(config.seed, kStreamRandomDir, i, 0);
        (void)d;
        const Vec3 org(box.lo.x + a * (box.hi.x - box.lo.x), box.lo.y + b * (box.hi.y - box.lo.y),
                       box.lo.z + c * (box.hi.z - box.lo.z));
        const float z = 1.0f - 2.0f * e, r = std::sqrt(std::max(0.0f, 1.0f - z * z)), phi = 6.28318530717958647692f * f;
        random.rays.push_back({org, 0.0f, Vec3(r * std::cos(phi), r * std::sin(phi), z), std::numeric_limits<float>::infinity()});
        random.pixels.push_back({std::uint32_t(i), 0});
    }
    return random;
}

}  // namespace

std::vector<RayBatch> record_workload(const Scene& scene, const ClosestTracer& trace, const RecordConfig& config) {
    const bool paper = config.workload != Workload::diffuse, diffuse = config.workload != Workload::paper;
    const RayBatch primary = primary_batch(scene, config);
    std::vector<Hit> primary_hits(primary.rays.size());
    trace(primary.rays, primary_hits);

    std::vector<RayBatch> out;
    if (paper) out = record_paper(scene, trace, config, primary, primary_hits);
    else out.push_back(primary);
    if (!diffuse) return out;
    for (RayBatch& p : record_diffuse_paths(scene, trace, config, primary, primary_hits)) out.push_back(std::move(p));
    out.push_back(record_ao(scene, config, primary, primary_hits));
    out.push_back(record_random(scene, config));
    return out;
}

}  // namespace lsb
