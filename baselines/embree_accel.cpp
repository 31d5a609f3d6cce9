#include "baselines/embree_accel.h"

#include <embree3/rtcore.h>
#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <stdexcept>
#include <thread>
#include <vector>

#include "baselines/embree_queries.h"
#include "core/budget.h"
#include "core/error.h"

namespace lsb {
namespace {

/// Embree's own allocations, as its device reports them (rtcSetDeviceMemoryMonitorFunction).
bool count_device_memory(void* user, ssize_t bytes, bool /*post*/) {
    static_cast<std::atomic<std::int64_t>*>(user)->fetch_add(bytes, std::memory_order_relaxed);
    return true;
}

/// Embree allocates inside rtcCommitScene, out of our reach, so its build is checked against
/// the budget beforehand with an estimate of its peak: kBuildBytesPerPrim per primitive plus
/// kBuildBytesFixed, and our padded copy of the vertices. Its device monitor measured a peak of
/// 81 (sphereflake) to 134 (sponza) bytes per primitive on the five bundled scenes, 2 threads.
constexpr std::uint64_t kBuildBytesPerPrim = 160;
constexpr std::uint64_t kBuildBytesFixed = 64 * 1024;

std::uint64_t estimated_build_bytes(const Scene& scene) {
    return kBuildBytesFixed + kBuildBytesPerPrim * scene.prim_count() + scene.vertices.size() * 3 * sizeof(float);
}

/// Packet widths the device runs natively (Embree's NATIVE_RAYn_SUPPORTED properties: false
/// where the ISA has no kernels of that width and Embree would emulate it).
std::vector<int> native_packet_widths(RTCDevice device) {
    std::vector<int> widths;
    const std::pair<int, RTCDeviceProperty> properties[] = {{4, RTC_DEVICE_PROPERTY_NATIVE_RAY4_SUPPORTED},
                                                            {8, RTC_DEVICE_PROPERTY_NATIVE_RAY8_SUPPORTED},
                                                            {16, RTC_DEVICE_PROPERTY_NATIVE_RAY16_SUPPORTED}};
    for (const auto& [width, property] : properties)
        if (rtcGetDeviceProperty(device, property) != 0) widths.push_back(width);
    return widths;
}

int packet_width(EmbreeMode mode) {
    switch (mode) {
    case EmbreeMode::packet4: return 4;
    case EmbreeMode::packet8: return 8;
    case EmbreeMode::packet16: return 16;
    default: return 0;
    }
}

std::string mode_name(EmbreeMode mode) { return kEmbreeModeNames[int(mode)]; }

std::string version_of(RTCDevice device) {
    const auto v = rtcGetDeviceProperty(device, RTC_DEVICE_PROPERTY_VERSION);  // e.g. 31305
    return fmt::format("{}.{}.{}", v / 10000, v / 100 % 100, v % 100);
}

class EmbreeAccel final : public Accel {
public:
    EmbreeAccel(EmbreeMode mode, bool refit, bool coherent) : mode_(mode), refit_(refit), coherent_(coherent) {}
    ~EmbreeAccel() override {
        if (scene_) rtcReleaseScene(scene_);
        if (device_) rtcReleaseDevice(device_);
    }

    std::string spec() const override {
        std::string keys = mode_ == EmbreeMode::single ? "" : ",mode=" + mode_name(mode_);
        if (refit_) keys += ",refit=1";
        if (coherent_) keys += ",coherent=1";
        return keys.empty() ? "embree" : "embree:" + keys.substr(1);
    }

    bool updatable() const override { return refit_; }
    void remove(std::span<const std::uint32_t> prims) override {
        if (!refit_) Accel::remove(prims);  // refuses
        // A refit moves the boxes: nothing to take out.
    }
    /// Refits the BVH to the scene's new positions (RTC_BUILD_QUALITY_REFIT geometry).
    void insert(std::span<const std::uint32_t> prims) override {
        if (!refit_) Accel::insert(prims);  // refuses
        if (scene_data_->triangle_count() > 0) {
            for (std::size_t i = 0; i < scene_data_->vertices.size(); ++i)
                for (int a = 0; a < 3; ++a) padded_vertices_[3 * i + a] = scene_data_->vertices[i][a];
            RTCGeometry g = rtcGetGeometry(scene_, ids_.triangle_geom);
            rtcUpdateGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0);
            rtcCommitGeometry(g);
        }
        if (scene_data_->sphere_count() > 0) {
            RTCGeometry g = rtcGetGeometry(scene_, sphere_geom_);
            rtcUpdateGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0);
            rtcCommitGeometry(g);
        }
        rtcCommitScene(scene_);
        if (rtcGetDeviceError(device_) != RTC_ERROR_NONE) throw std::runtime_error("embree: refit failed");
    }

    void build(const Scene& scene, const BuildOptions& options) override {
        scene_data_ = &scene;
        // Pinned ISA and thread count so that runs are reproducible across machines.
        const std::uint64_t estimate = estimated_build_bytes(scene);
        if (options.memory_budget_bytes != 0 && estimate > options.memory_budget_bytes)
            throw over_budget("embree", estimate,
                              "estimated: " + std::to_string(kBuildBytesPerPrim) + " bytes per primitive for the BVH build",
                              options.memory_budget_bytes);
        const int threads = options.threads > 0 ? options.threads : int(std::thread::hardware_concurrency());
        const std::string isa = embree_isa();
        const std::string config = fmt::format("threads={},isa={},set_affinity=0,verbose=0", threads, isa);
        device_ = rtcNewDevice(config.c_str());
        if (!device_) throw std::runtime_error("embree: rtcNewDevice failed (" + config + ")");
        check_mode(isa);
        rtcSetDeviceMemoryMonitorFunction(device_, count_device_memory, &device_bytes_);
        scene_ = rtcNewScene(device_);
        rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);
        rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_MEDIUM);
        settings_ = fmt::format("isa={},quality=medium,flags=robust,threads={},version={}{}{}", isa, threads,
                                version_of(device_), refit_ ? ",geometry=refit" : "",
                                coherent_ ? ",context=coherence" : "");

        if (scene.triangle_count() > 0) attach_triangles(scene);
        if (scene.sphere_count() > 0) attach_spheres(scene);
        rtcCommitScene(scene_);
        if (rtcGetDeviceError(device_) != RTC_ERROR_NONE) throw std::runtime_error("embree: scene build failed");
    }

    void intersect(std::span<const Ray> rays, std::span<Hit> hits, TraceCounters* counters) const override {
        intersect_chunk(rays, hits, counters, Coherence::incoherent);
    }

    void occluded(std::span<const Ray> rays, std::span<std::uint8_t> occluded, TraceCounters* counters) const override {
        occluded_chunk(rays, occluded, counters, Coherence::incoherent);
    }

    void intersect_chunk(std::span<const Ray> rays, std::span<Hit> hits, TraceCounters*,
                         Coherence coherence) const override {
        RTCIntersectContext context = context_for(coherence);
        switch (mode_) {
        case EmbreeMode::single: return embree_intersect_single(scene_, context, ids_, rays, hits);
        case EmbreeMode::packet4: return embree_intersect_packets<4>(scene_, context, ids_, rays, hits);
        case EmbreeMode::packet8: return embree_intersect_packets<8>(scene_, context, ids_, rays, hits);
        case EmbreeMode::packet16: return embree_intersect_packets<16>(scene_, context, ids_, rays, hits);
        case EmbreeMode::stream: return embree_intersect_stream(scene_, context, ids_, rays, hits);
        }
    }

    void occluded_chunk(std::span<const Ray> rays, std::span<std::uint8_t> occluded, TraceCounters*,
                        Coherence coherence) const override {
        RTCIntersectContext context = context_for(coherence);
        switch (mode_) {
        case EmbreeMode::single: return embree_occluded_single(scene_, context, rays, occluded);
        case EmbreeMode::packet4: return embree_occluded_packets<4>(scene_, context, rays, occluded);
        case EmbreeMode::packet8: return embree_occluded_packets<8>(scene_, context, rays, occluded);
        case EmbreeMode::packet16: return embree_occluded_packets<16>(scene_, context, rays, occluded);
        case EmbreeMode::stream: return embree_occluded_stream(scene_, context, rays, occluded);
        }
    }

    std::string settings() const override { return settings_; }

    MemoryReport memory() const override {
        MemoryReport report{{{"bvh (device monitor)", std::uint64_t(device_bytes_.load())}}};
        if (!ids_.triangle_map.empty()) {
            report.parts.push_back({"triangle id map", ids_.triangle_map.size() * sizeof(std::uint32_t)});
            report.parts.push_back({"valid triangle indices", valid_indices_.size() * sizeof(std::uint32_t)});
        }
        return report;
    }

private:
    /// Refuses a mode this Embree would not run natively: a packet width without kernels at the
    /// pinned ISA, or packets and streams in a library built without them.
    void check_mode(const std::string& isa) const {
        const int width = packet_width(mode_);
        const bool streams = rtcGetDeviceProperty(device_, RTC_DEVICE_PROPERTY_RAY_STREAM_SUPPORTED) != 0;
        const std::vector<int> widths = streams ? native_packet_widths(device_) : std::vector<int>{};
        if (mode_ == EmbreeMode::single || (mode_ == EmbreeMode::stream && streams) ||
            std::find(widths.begin(), widths.end(), width) != widths.end())
            return;
        std::string accepted = "single";
        for (int w : widths) accepted += fmt::format("|packet{}", w);
        if (streams) accepted += "|stream";
        throw InputError(fmt::format("embree: mode={} is not native at the pinned ISA {} (Embree would emulate it); "
                                     "accepted here: mode={}",
                                     mode_name(mode_), isa, accepted));
    }

    /// Single rays and packets keep Embree's default context unless coherent=1; a stream is
    /// always told the coherence.
    RTCIntersectContext context_for(Coherence coherence) const {
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        if (mode_ == EmbreeMode::stream || coherent_)
            context.flags = coherence == Coherence::coherent ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT
                                                             : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
        return context;
    }

    void attach_triangles(const Scene& scene) {
        // Zero-area triangles are never hit by the in-house intersector; leave them out here
        // too and map Embree's primitive ids back to the scene's.
        const std::uint32_t* indices = scene.indices.data();
        std::size_t count = scene.triangle_count();
        bool any_degenerate = false;
        for (std::uint8_t d : scene.degenerate) any_degenerate |= d != 0;
        if (any_degenerate) {
            for (std::uint32_t i = 0; i < scene.triangle_count(); ++i) {
                if (scene.degenerate[i]) continue;
                ids_.triangle_map.push_back(i);
                valid_indices_.insert(valid_indices_.end(), &scene.indices[3 * i], &scene.indices[3 * i] + 3);
            }
            indices = valid_indices_.data();
            count = ids_.triangle_map.size();
        }
        // Embree reads 16 bytes at the last vertex: keep a padded copy of the positions.
        padded_vertices_.assign(scene.vertices.size() * 3 + 1, 0.0f);
        for (std::size_t i = 0; i < scene.vertices.size(); ++i)
            for (int a = 0; a < 3; ++a) padded_vertices_[3 * i + a] = scene.vertices[i][a];

        RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
        rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, padded_vertices_.data(), 0,
                                   3 * sizeof(float), scene.vertices.size());
        rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, indices, 0,
                                   3 * sizeof(std::uint32_t), count);
        if (refit_) rtcSetGeometryBuildQuality(g, RTC_BUILD_QUALITY_REFIT);
        rtcCommitGeometry(g);
        ids_.triangle_geom = rtcAttachGeometry(scene_, g);
        rtcReleaseGeometry(g);
    }

    void attach_spheres(const Scene& scene) {
        static_assert(sizeof(Sphere) == 4 * sizeof(float), "Sphere must be x,y,z,r for RTC_FORMAT_FLOAT4");
        RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_SPHERE_POINT);
        rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, scene.spheres.data(), 0,
                                   sizeof(Sphere), scene.sphere_count());
        if (refit_) rtcSetGeometryBuildQuality(g, RTC_BUILD_QUALITY_REFIT);
        rtcCommitGeometry(g);
        sphere_geom_ = rtcAttachGeometry(scene_, g);
        rtcReleaseGeometry(g);
        ids_.sphere_base = scene.triangle_count();
    }

    EmbreeMode mode_;
    bool refit_;
    bool coherent_;  ///< single rays and packets told the chunk's coherence
    const Scene* scene_data_ = nullptr;
    unsigned sphere_geom_ = RTC_INVALID_GEOMETRY_ID;
    RTCDevice device_ = nullptr;
    RTCScene scene_ = nullptr;
    mutable std::atomic<std::int64_t> device_bytes_{0};
    EmbreeIds ids_;
    std::vector<float> padded_vertices_;
    std::vector<std::uint32_t> valid_indices_;
    std::string settings_;
};

}  // namespace

std::string embree_isa() { return __builtin_cpu_supports("avx2") ? "avx2" : "sse4.2"; }

std::unique_ptr<Accel> make_embree_accel(EmbreeMode mode, bool refit, bool coherent) {
    return std::make_unique<EmbreeAccel>(mode, refit, coherent);
}

}  // namespace lsb
