// lsbench render: a shaded image of a scene view (primary rays, diffuse light from the
// scene's lights with shadow rays), or a per-pixel heat map of a cost counter.
#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>

#include "core/error.h"
#include "core/primitive.h"
#include "harness/built_accel.h"
#include "harness/commands/commands.h"
#include "harness/png_writer.h"
#include "harness/trace.h"
#include "io/scene_loader.h"
#include "rays/recorder.h"

namespace lsb {
namespace {

constexpr float kAmbient = 0.18f;

std::uint8_t to_byte(float linear) {  // gamma 2.2, clamped
    return std::uint8_t(std::lround(255.0f * std::pow(std::clamp(linear, 0.0f, 1.0f), 1.0f / 2.2f)));
}

/// Where each primary ray's light comes from: a shadow ray per hit point and light.
struct ShadowLink {
    std::uint32_t pixel;
    float cosine;  ///< of the light at the surface, > 0
};

/// Diffuse grey tinted by the normal (so that faces are told apart), lit by every light
/// of the scene that a shadow ray reaches; misses get a dim sky. `visible` finds the surfaces,
/// `shadows` answers the shadow rays (an approximate structure only does the latter).
std::vector<std::uint8_t> shade(const Scene& scene, const Accel& visible, const Accel& shadows,
                                const std::vector<Ray>& primary, int threads) {
    const TraceableRays traceable = select_traceable(primary);
    std::vector<Hit> hits;
    trace_closest(visible, traceable, threads, hits, nullptr);

    std::vector<Vec3> albedo(primary.size(), Vec3(0));
    std::vector<Ray> shadow;
    std::vector<ShadowLink> links;
    const float light_weight = scene.lights.empty() ? 1.0f : 1.0f / float(scene.lights.size());
    std::vector<float> light(primary.size(), 0.0f);
    const float magnitude = scene_magnitude(scene.bounds);
    for (std::size_t i = 0; i < primary.size(); ++i) {
        if (!hits[i].found()) continue;
        const Vec3 p = hit_point(scene, primary[i], hits[i]);
        Vec3 n = geometric_normal(scene, hits[i].prim, p);
        if (dot(n, primary[i].dir) > 0.0f) n = -n;  // the side the camera sees
        albedo[i] = Vec3(0.72f) * 0.65f + (n * 0.5f + Vec3(0.5f)) * 0.35f;
        if (scene.lights.empty()) {  // a head light, unshadowed
            light[i] = std::max(0.0f, -dot(n, normalize(primary[i].dir)));
            continue;
        }
        const Vec3 org = offset_origin(p, n, magnitude);
        for (const Vec3& l : scene.lights) {
            const Vec3 to_light = l - org;
            const float dist = length(to_light);
            const float cosine = dot(to_light, n) / dist;
            if (!(cosine > 0.0f)) continue;
            shadow.push_back({org, 0.0f, to_light / dist, dist});
            links.push_back({std::uint32_t(i), cosine});
        }
    }
    std::vector<std::uint8_t> occluded;
    trace_occluded(shadows, select_traceable(shadow), threads, occluded, nullptr);
    for (std::size_t s = 0; s < links.size(); ++s)
        if (!occluded[s]) light[links[s].pixel] += links[s].cosine * light_weight;

    std::vector<std::uint8_t> rgb(primary.size() * 3);
    for (std::size_t i = 0; i < primary.size(); ++i) {
        Vec3 c;
        if (hits[i].found()) {
            c = albedo[i] * (kAmbient + (1.0f - kAmbient) * std::min(1.2f * light[i], 1.0f));
        } else {
            const float up = 0.5f + 0.5f * normalize(primary[i].dir).y;
            c = Vec3(0.05f, 0.06f, 0.09f) * (1.0f - up) + Vec3(0.16f, 0.2f, 0.28f) * up;
        }
        for (int a = 0; a < 3; ++a) rgb[3 * i + a] = to_byte(c[a]);
    }
    return rgb;
}

/// A perceptually ordered ramp, dark (cheap) to bright (expensive): five stops of inferno.
std::array<std::uint8_t, 3> ramp(float v) {
    static constexpr float kStops[5][3] = {
        {0, 0, 4}, {87, 16, 110}, {188, 55, 84}, {249, 142, 9}, {252, 255, 164}};
    const float x = std::clamp(v, 0.0f, 1.0f) * 4.0f;
    const int i = std::min(int(x), 3);
    const float f = x - float(i);
    std::array<std::uint8_t, 3> out{};
    for (int a = 0; a < 3; ++a) out[a] = std::uint8_t(std::lround(kStops[i][a] * (1 - f) + kStops[i + 1][a] * f));
    return out;
}

/// Per-pixel cost: each pixel's ray traced on its own with counters (fine for a picture).
std::vector<std::uint8_t> heat_map(const Accel& accel, const std::vector<Ray>& primary, bool nodes, int threads,
                                   const std::string& what) {
    std::vector<std::uint64_t> cost(primary.size(), 0);
    tbb::task_arena arena(resolve_threads(threads));
    arena.execute([&] {
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, primary.size(), kChunkRays), [&](const auto& r) {
            for (std::size_t i = r.begin(); i != r.end(); ++i) {
                if (!is_traceable(primary[i])) continue;
                TraceCounters c;
                Hit hit;
                accel.intersect(std::span(&primary[i], 1), std::span(&hit, 1), &c);
                cost[i] = nodes ? c.node_visits : c.prim_tests;
            }
        });
    });
    const std::uint64_t max = *std::max_element(cost.begin(), cost.end());
    double sum = 0;
    for (std::uint64_t c : cost) sum += double(c);
    fmt::print("heatmap {}: max {} per ray, mean {:.2f} (colour ramp 0..{}, dark to bright)\n", what, max,
               sum / double(cost.size()), max);
    std::vector<std::uint8_t> rgb(primary.size() * 3);
    for (std::size_t i = 0; i < primary.size(); ++i) {
        const auto c = ramp(max ? float(double(cost[i]) / double(max)) : 0.0f);
        std::copy(c.begin(), c.end(), rgb.begin() + std::ptrdiff_t(3 * i));
    }
    return rgb;
}

}  // namespace

int run_render(const RenderOptions& o) {
    if (o.resolution < 1 || o.resolution > 8192) throw InputError(fmt::format("--res {} is out of range (1..8192)", o.resolution));
    if (!o.heatmap.empty() && o.heatmap != "nodes" && o.heatmap != "prims")
        throw InputError(fmt::format("--heatmap '{}': accepted are nodes and prims", o.heatmap));
    if (o.threads < 0) throw InputError("--threads must be >= 0 (0: all)");
    const AccelSpec spec = parse_accel_spec(o.accel);

    const Scene scene = load_scene(o.scene);
    if (o.view < 0 || std::size_t(o.view) >= scene.views.size())
        throw InputError(fmt::format("--view {} is out of range: scene '{}' has views 0..{}", o.view, scene.name,
                                     scene.views.size() - 1));
    const BuiltAccel built = build_structure(spec, scene, {o.threads, 0});
    const bool nodes = o.heatmap == "nodes";
    if (!o.heatmap.empty()) {
        const CounterSupport support = built.accel->counter_support();
        if (nodes ? !support.node_visits : !support.prim_tests)
            throw InputError(fmt::format("{} does not count {}; try a structure that does (bruteforce counts prims, "
                                         "the in-house trees both)", spec.canonical(),
                                         nodes ? "node visits" : "primitive tests"));
    }

    const auto t0 = std::chrono::steady_clock::now();
    const Camera& camera = scene.views[std::size_t(o.view)];
    std::vector<Ray> primary;
    primary.reserve(std::size_t(o.resolution) * std::size_t(o.resolution));
    for (int y = 0; y < o.resolution; ++y)
        for (int x = 0; x < o.resolution; ++x) primary.push_back(camera.primary_ray(x, y, o.resolution));
    // An approximate structure answers the shadow rays only; Embree finds the visible surfaces.
    std::unique_ptr<BuiltAccel> finder;
    if (built.accel->approximate()) {
        if (!o.heatmap.empty())
            throw InputError(fmt::format("{} is approximate: render it without --heatmap (its shadows)", spec.canonical()));
        finder = std::make_unique<BuiltAccel>(build_structure(parse_accel_spec("embree"), scene, {o.threads, 0}));
    }
    const Accel& visible = finder ? *finder->accel : *built.accel;
    const std::vector<std::uint8_t> rgb = o.heatmap.empty()
                                              ? shade(scene, visible, *built.accel, primary, o.threads)
                                              : heat_map(*built.accel, primary, nodes, o.threads, o.heatmap);
    write_png(o.out, o.resolution, o.resolution, rgb);
    fmt::print("render {} {} view {}: {}x{}, built in {:.3f} s, traced in {:.3f} s, wrote {}\n", scene.name,
               spec.canonical(), o.view, o.resolution, o.resolution, built.build_s,
               std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), o.out);
    return 0;
}

}  // namespace lsb
