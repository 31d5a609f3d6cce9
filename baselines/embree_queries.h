#pragma once
/// Embree's queries by mode (EmbreeMode, embree_accel.h): one ray per call, SoA packets of 4,
/// 8 or 16 rays with a valid mask for a short last packet, or the whole span as streams of up
/// to kStreamRays rays. Every mode hands Embree the same rays and reads back the same fields;
/// EmbreeIds turns Embree's (geometry, primitive) ids into the scene's.
#include <embree3/rtcore.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "core/ray.h"

namespace lsb {

/// Embree's ids to the scene's primitive ids: triangles first (degenerate ones left out of
/// Embree's geometry, so mapped), then spheres.
struct EmbreeIds {
    unsigned triangle_geom = RTC_INVALID_GEOMETRY_ID;
    std::uint32_t sphere_base = 0;
    std::vector<std::uint32_t> triangle_map;  ///< Embree's triangle -> the scene's; empty: the same

    Hit hit(float tfar, unsigned geom, unsigned prim) const {
        if (geom == RTC_INVALID_GEOMETRY_ID) return Hit{};
        if (geom != triangle_geom) return {tfar, sphere_base + prim};
        return {tfar, triangle_map.empty() ? prim : triangle_map[prim]};
    }
};

/// One ray of Embree's single-ray and stream layouts.
inline void set_embree_ray(const Ray& src, RTCRay& r) {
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

/// Embree marks an occluded ray by setting its tfar to -inf.
inline bool embree_occluded(float tfar) { return tfar == -std::numeric_limits<float>::infinity(); }

// ---- single rays: rtcIntersect1 / rtcOccluded1 ----

inline void embree_intersect_single(RTCScene scene, RTCIntersectContext& context, const EmbreeIds& ids,
                                    std::span<const Ray> rays, std::span<Hit> hits) {
    for (std::size_t i = 0; i < rays.size(); ++i) {
        RTCRayHit rh;
        set_embree_ray(rays[i], rh.ray);
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(scene, &context, &rh);
        hits[i] = ids.hit(rh.ray.tfar, rh.hit.geomID, rh.hit.primID);
    }
}

inline void embree_occluded_single(RTCScene scene, RTCIntersectContext& context, std::span<const Ray> rays,
                                   std::span<std::uint8_t> occluded) {
    for (std::size_t i = 0; i < rays.size(); ++i) {
        RTCRay r;
        set_embree_ray(rays[i], r);
        rtcOccluded1(scene, &context, &r);
        occluded[i] = embree_occluded(r.tfar) ? 1 : 0;
    }
}

// ---- packets: rtcIntersect4/8/16 / rtcOccluded4/8/16 ----

/// Embree's packet types and calls of one width.
template <int W>
struct EmbreePacket;
template <>
struct EmbreePacket<4> {
    using RayHitN = RTCRayHit4;
    using RayN = RTCRay4;
    static void intersect(const int* v, RTCScene s, RTCIntersectContext* c, RayHitN* r) { rtcIntersect4(v, s, c, r); }
    static void occluded(const int* v, RTCScene s, RTCIntersectContext* c, RayN* r) { rtcOccluded4(v, s, c, r); }
};
template <>
struct EmbreePacket<8> {
    using RayHitN = RTCRayHit8;
    using RayN = RTCRay8;
    static void intersect(const int* v, RTCScene s, RTCIntersectContext* c, RayHitN* r) { rtcIntersect8(v, s, c, r); }
    static void occluded(const int* v, RTCScene s, RTCIntersectContext* c, RayN* r) { rtcOccluded8(v, s, c, r); }
};
template <>
struct EmbreePacket<16> {
    using RayHitN = RTCRayHit16;
    using RayN = RTCRay16;
    static void intersect(const int* v, RTCScene s, RTCIntersectContext* c, RayHitN* r) { rtcIntersect16(v, s, c, r); }
    static void occluded(const int* v, RTCScene s, RTCIntersectContext* c, RayN* r) { rtcOccluded16(v, s, c, r); }
};

/// Lane k of a packet. A lane past the end of a short last packet gets the packet's first ray
/// (defined values) and is left out by the valid mask.
template <class RayN>
void set_embree_lane(const Ray& src, RayN& r, int k) {
    r.org_x[k] = src.org.x;
    r.org_y[k] = src.org.y;
    r.org_z[k] = src.org.z;
    r.dir_x[k] = src.dir.x;
    r.dir_y[k] = src.dir.y;
    r.dir_z[k] = src.dir.z;
    r.tnear[k] = src.tnear;
    r.tfar[k] = src.tfar;
    r.time[k] = 0.0f;
    r.mask[k] = 0xffffffffu;
    r.id[k] = 0;
    r.flags[k] = 0;
}

/// The valid mask of the packet starting at ray `begin`: -1 for the lanes with a ray.
template <int W>
std::size_t fill_valid(std::array<int, W>& valid, std::size_t begin, std::size_t count) {
    const std::size_t n = std::min<std::size_t>(W, count - begin);
    for (int k = 0; k < W; ++k) valid[std::size_t(k)] = std::size_t(k) < n ? -1 : 0;
    return n;
}

template <int W>
void embree_intersect_packets(RTCScene scene, RTCIntersectContext& context, const EmbreeIds& ids,
                              std::span<const Ray> rays, std::span<Hit> hits) {
    for (std::size_t b = 0; b < rays.size(); b += W) {
        alignas(64) std::array<int, W> valid;
        const std::size_t n = fill_valid<W>(valid, b, rays.size());
        typename EmbreePacket<W>::RayHitN rh;
        for (int k = 0; k < W; ++k) {
            set_embree_lane(rays[b + (std::size_t(k) < n ? std::size_t(k) : 0)], rh.ray, k);
            rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
            rh.hit.primID[k] = RTC_INVALID_GEOMETRY_ID;
        }
        EmbreePacket<W>::intersect(valid.data(), scene, &context, &rh);
        for (std::size_t k = 0; k < n; ++k) hits[b + k] = ids.hit(rh.ray.tfar[k], rh.hit.geomID[k], rh.hit.primID[k]);
    }
}

template <int W>
void embree_occluded_packets(RTCScene scene, RTCIntersectContext& context, std::span<const Ray> rays,
                             std::span<std::uint8_t> occluded) {
    for (std::size_t b = 0; b < rays.size(); b += W) {
        alignas(64) std::array<int, W> valid;
        const std::size_t n = fill_valid<W>(valid, b, rays.size());
        typename EmbreePacket<W>::RayN r;
        for (int k = 0; k < W; ++k) set_embree_lane(rays[b + (std::size_t(k) < n ? std::size_t(k) : 0)], r, k);
        EmbreePacket<W>::occluded(valid.data(), scene, &context, &r);
        for (std::size_t k = 0; k < n; ++k) occluded[b + k] = embree_occluded(r.tfar[k]) ? 1 : 0;
    }
}

// ---- streams: rtcIntersect1M / rtcOccluded1M ----

/// Rays per stream call: the trace loop's whole chunk (256 rays) in one call.
inline constexpr std::size_t kStreamRays = 256;

inline void embree_intersect_stream(RTCScene scene, RTCIntersectContext& context, const EmbreeIds& ids,
                                    std::span<const Ray> rays, std::span<Hit> hits) {
    std::array<RTCRayHit, kStreamRays> stream;
    for (std::size_t b = 0; b < rays.size(); b += kStreamRays) {
        const std::size_t n = std::min(kStreamRays, rays.size() - b);
        for (std::size_t i = 0; i < n; ++i) {
            set_embree_ray(rays[b + i], stream[i].ray);
            stream[i].hit.geomID = RTC_INVALID_GEOMETRY_ID;
            stream[i].hit.primID = RTC_INVALID_GEOMETRY_ID;
        }
        rtcIntersect1M(scene, &context, stream.data(), unsigned(n), sizeof(RTCRayHit));
        for (std::size_t i = 0; i < n; ++i)
            hits[b + i] = ids.hit(stream[i].ray.tfar, stream[i].hit.geomID, stream[i].hit.primID);
    }
}

inline void embree_occluded_stream(RTCScene scene, RTCIntersectContext& context, std::span<const Ray> rays,
                                   std::span<std::uint8_t> occluded) {
    std::array<RTCRay, kStreamRays> stream;
    for (std::size_t b = 0; b < rays.size(); b += kStreamRays) {
        const std::size_t n = std::min(kStreamRays, rays.size() - b);
        for (std::size_t i = 0; i < n; ++i) set_embree_ray(rays[b + i], stream[i]);
        rtcOccluded1M(scene, &context, stream.data(), unsigned(n), sizeof(RTCRay));
        for (std::size_t i = 0; i < n; ++i) occluded[b + i] = embree_occluded(stream[i].tfar) ? 1 : 0;
    }
}

}  // namespace lsb
