#include "baselines/embree_accel.h"

#include <embree3/rtcore.h>
#include <fmt/format.h>

#include <atomic>
#include <limits>
#include <stdexcept>
#include <thread>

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

class EmbreeAccel final : public Accel {
public:
    ~EmbreeAccel() override {
        if (scene_) rtcReleaseScene(scene_);
        if (device_) rtcReleaseDevice(device_);
    }

    std::string spec() const override { return "embree"; }

    void build(const Scene& scene, const BuildOptions& options) override {
        // Pinned ISA and thread count so that runs are reproducible across machines.
        const std::uint64_t estimate = estimated_build_bytes(scene);
        if (options.memory_budget_bytes != 0 && estimate > options.memory_budget_bytes)
            throw over_budget("embree", estimate,
                              "estimated: " + std::to_string(kBuildBytesPerPrim) + " bytes per primitive for the BVH build",
                              options.memory_budget_bytes);
        const int threads = options.threads > 0 ? options.threads : int(std::thread::hardware_concurrency());
        const char* isa = __builtin_cpu_supports("avx2") ? "avx2" : "sse4.2";
        const std::string config = fmt::format("threads={},isa={},set_affinity=0,verbose=0", threads, isa);
        device_ = rtcNewDevice(config.c_str());
        if (!device_) throw std::runtime_error("embree: rtcNewDevice failed (" + config + ")");
        rtcSetDeviceMemoryMonitorFunction(device_, count_device_memory, &device_bytes_);
        scene_ = rtcNewScene(device_);
        rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);
        rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_MEDIUM);

        if (scene.triangle_count() > 0) attach_triangles(scene);
        if (scene.sphere_count() > 0) attach_spheres(scene);
        rtcCommitScene(scene_);
        if (rtcGetDeviceError(device_) != RTC_ERROR_NONE) throw std::runtime_error("embree: scene build failed");
    }

    void intersect(std::span<const Ray> rays, std::span<Hit> hits, TraceCounters*) const override {
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        for (std::size_t i = 0; i < rays.size(); ++i) {
            RTCRayHit rh;
            set_ray(rays[i], rh.ray);
            rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
            rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
            rtcIntersect1(scene_, &context, &rh);
            Hit hit;
            if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID) {
                hit.t = rh.ray.tfar;
                hit.prim = rh.hit.geomID == triangle_geom_ ? triangle_id(rh.hit.primID) : sphere_base_ + rh.hit.primID;
            }
            hits[i] = hit;
        }
    }

    void occluded(std::span<const Ray> rays, std::span<std::uint8_t> occluded, TraceCounters*) const override {
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        for (std::size_t i = 0; i < rays.size(); ++i) {
            RTCRay r;
            set_ray(rays[i], r);
            rtcOccluded1(scene_, &context, &r);
            occluded[i] = r.tfar == -std::numeric_limits<float>::infinity() ? 1 : 0;
        }
    }

    MemoryReport memory() const override {
        MemoryReport report{{{"bvh (device monitor)", std::uint64_t(device_bytes_.load())}}};
        if (!triangle_map_.empty()) {
            report.parts.push_back({"triangle id map", triangle_map_.size() * sizeof(std::uint32_t)});
            report.parts.push_back({"valid triangle indices", valid_indices_.size() * sizeof(std::uint32_t)});
        }
        return report;
    }

private:
    static void set_ray(const Ray& src, RTCRay& r) {
        r.org_x = src.org.x;
        r.org_y = src.org.y;
        r.org_z = src.org.z;
        r.dir_x = src.dir.x;
        r.dir_y = src.dir.y;
        r.dir_z = src.dir.z;
        r.tnear = src.tnear;
        r.tfar = src.tfar;
        r.time = 0.0f;
        r.mask = 0xffffffffu;
        r.id = 0;
        r.flags = 0;
    }

    std::uint32_t triangle_id(std::uint32_t prim) const { return triangle_map_.empty() ? prim : triangle_map_[prim]; }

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
                triangle_map_.push_back(i);
                valid_indices_.insert(valid_indices_.end(), &scene.indices[3 * i], &scene.indices[3 * i] + 3);
            }
            indices = valid_indices_.data();
            count = triangle_map_.size();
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
        rtcCommitGeometry(g);
        triangle_geom_ = rtcAttachGeometry(scene_, g);
        rtcReleaseGeometry(g);
    }

    void attach_spheres(const Scene& scene) {
        static_assert(sizeof(Sphere) == 4 * sizeof(float), "Sphere must be x,y,z,r for RTC_FORMAT_FLOAT4");
        RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_SPHERE_POINT);
        rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, scene.spheres.data(), 0,
                                   sizeof(Sphere), scene.sphere_count());
        rtcCommitGeometry(g);
        rtcAttachGeometry(scene_, g);
        rtcReleaseGeometry(g);
        sphere_base_ = scene.triangle_count();
    }

    RTCDevice device_ = nullptr;
    RTCScene scene_ = nullptr;
    mutable std::atomic<std::int64_t> device_bytes_{0};
    unsigned triangle_geom_ = RTC_INVALID_GEOMETRY_ID;
    std::uint32_t sphere_base_ = 0;
    std::vector<float> padded_vertices_;
    std::vector<std::uint32_t> valid_indices_;
    std::vector<std::uint32_t> triangle_map_;
};

}  // namespace

std::unique_ptr<Accel> make_embree_accel() { return std::make_unique<EmbreeAccel>(); }

}  // namespace lsb
