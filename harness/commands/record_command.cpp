// lsbench record: the paper's workload of one view, written as one file per batch.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <filesystem>

#include "core/error.h"
#include "harness/built_accel.h"
#include "harness/commands/commands.h"
#include "harness/registry.h"
#include "harness/trace.h"
#include "io/scene_loader.h"
#include "rays/pixel_file.h"
#include "rays/recorder.h"

namespace lsb {
namespace {

void check_against_scene(const Scene& scene, const RecordConfig& config) {
    if (config.view < 0 || std::size_t(config.view) >= scene.views.size())
        throw InputError(fmt::format("--view {} is out of range: scene '{}' has views 0..{}", config.view, scene.name,
                                     scene.views.size() - 1));
    if (config.lights < 0 || std::size_t(config.lights) > scene.lights.size())
        throw InputError(
            fmt::format("--lights {}: scene '{}' has {} lights", config.lights, scene.name, scene.lights.size()));
}

}  // namespace

std::vector<RayBatch> record_into(const Scene& scene, const Accel& tracer, const RecordConfig& config,
                                  const std::string& out, int threads) {
    check_against_scene(scene, config);
    std::error_code ec;
    std::filesystem::create_directories(out, ec);
    if (ec || !std::filesystem::is_directory(out))
        throw InputError(fmt::format("cannot create output folder '{}': {}", out, ec ? ec.message() : "not a folder"));

    const auto t1 = std::chrono::steady_clock::now();
    // The recorder's own rays get the batch files' checks too: a camera or a bounce outside
    // the supported range is refused, and an untraceable ray is a miss, never handed to Embree.
    const auto trace = [&](std::span<const Ray> rays, std::span<Hit> hits) {
        check_rays_in_range(rays, "the rays recorded on scene '" + scene.name + "'");
        std::vector<Hit> found;
        trace_closest(tracer, select_traceable(rays), threads, found, nullptr);
        std::copy(found.begin(), found.end(), hits.begin());
    };
    std::vector<RayBatch> batches = record_workload(scene, trace, config);
    const auto t2 = std::chrono::steady_clock::now();
    std::uint64_t total = 0;
    for (BatchKind kind : all_batch_kinds()) {  // no stale batch of an earlier, longer recording
        std::filesystem::remove(batch_path(out, kind), ec);
        std::filesystem::remove(pixel_path(out, kind), ec);
    }
    for (const RayBatch& b : batches) {
        write_batch(batch_path(out, b.kind), b);
        write_pixels(pixel_path(out, b.kind), b);  // beside it: where each ray comes from (--order tile8)
        fmt::print("record {} {}: {} rays, coherence {:.3f}\n", scene.name, batch_name(b.kind), b.rays.size(),
                   batch_coherence(b.rays));
        total += b.rays.size();
    }
    const auto t3 = std::chrono::steady_clock::now();
    fmt::print("record {}: {} rays in {} batches, traced in {:.2f} s, written in {:.2f} s to {}\n", scene.name, total,
               batches.size(), std::chrono::duration<double>(t2 - t1).count(),
               std::chrono::duration<double>(t3 - t2).count(), out);
    std::fflush(stdout);
    return batches;
}

RecordConfig record_config(const RecordOptions& o) {
    if (o.resolution < 1 || o.resolution > 8192) throw InputError(fmt::format("--res {} is out of range (1..8192)", o.resolution));
    if (o.bounces < 0 || o.bounces > kMaxBounces)
        throw InputError(fmt::format("--bounces {} is out of range (0..{})", o.bounces, kMaxBounces));
    if (o.lights < 0) throw InputError("--lights must be >= 0");
    const auto workload = parse_workload(o.workload);
    if (!workload) throw InputError(fmt::format("--workload '{}' is not accepted (accepted: paper, diffuse, all)", o.workload));
    if (o.diffuse_bounces < 1 || o.diffuse_bounces > kMaxBounces)
        throw InputError(fmt::format("--diffuse-bounces {} is out of range (1..{})", o.diffuse_bounces, kMaxBounces));
    if (o.ao_rays < 1 || o.ao_rays > 64) throw InputError(fmt::format("--ao-rays {} is out of range (1..64)", o.ao_rays));
    if (!(o.ao_distance > 0.0f && o.ao_distance <= 10.0f))
        throw InputError(fmt::format("--ao-distance {} is out of range: a fraction of the scene diagonal in (0, 10]",
                                     o.ao_distance));
    RecordConfig c;
    c.resolution = o.resolution;
    c.bounces = o.bounces;
    c.lights = o.lights;
    c.view = o.view;
    c.workload = *workload;
    c.diffuse_bounces = o.diffuse_bounces;
    c.ao_rays = o.ao_rays;
    c.ao_distance = o.ao_distance;
    c.seed = o.seed;
    return c;
}

int run_record(const RecordOptions& o) {
    const RecordConfig config = record_config(o);
    const AccelSpec spec = parse_accel_spec(o.tracer);

    const auto t0 = std::chrono::steady_clock::now();
    const Scene scene = load_scene(o.scene);
    check_against_scene(scene, config);  // before any work
    const BuiltAccel tracer = build_structure(spec, scene, {o.threads, 0});
    fmt::print("record {}: {} primitives, loaded and built {} in {:.2f} s\n", scene.name, scene.prim_count(),
               spec.canonical(), std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    record_into(scene, *tracer.accel, config, o.out, o.threads);
    return 0;
}

}  // namespace lsb
