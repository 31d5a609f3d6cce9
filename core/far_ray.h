#pragma once
/// Rays whose origin is far from the scene, computed from a point near it (DESIGN.md, "Far
/// rays"). The shared intersectors translate vertices by the origin in float and the walks
/// compute cells and crossings from it, so their errors grow with the origin's distance;
/// beyond a few thousand scene sizes they exceed the binning margin and a structure no longer
/// finds what the brute force finds. For such a ray both compute from the point of parameter
/// `shift` of the ray's line, placed near the scene (core/primitive.h, core/near_walk.h).
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>

#include "core/aabb.h"
#include "core/ray.h"

namespace lsb {

/// Origins farther than this many scene magnitudes (max norm) are walked from near the scene.
inline constexpr float kFarOriginScale = 8.0f;

/// The frame of a far ray: the same direction from the point of parameter `shift`, so the
/// original's parameter t is shift + the frame's t; [0, ray.tfar] covers the original's
/// segment inside the scene's box.
struct NearFrame {
    Ray ray;
    float shift = 0;
};

/// Per scene (Scene::far_rays): which origins are far, and the box a far ray's frame starts before.
class FarRays {
public:
    FarRays() = default;
    explicit FarRays(const Aabb& bounds) {
        if (bounds.is_empty()) return;
        const float magnitude = std::max(max_component(max(abs(bounds.lo), abs(bounds.hi))), bounds.diagonal());
        if (!(magnitude > 0.0f)) return;
        threshold_ = kFarOriginScale * magnitude;
        // The frame starts a quarter of the magnitude before this box: far more than any
        // rounding of the start point, far less than the distance it replaces.
        const double gap = 0.25 * double(magnitude);
        for (int a = 0; a < 3; ++a) lo_[a] = double(bounds.lo[a]) - gap, hi_[a] = double(bounds.hi[a]) + gap;
    }

    bool is_far(const Ray& r) const { return max_component(abs(r.org)) > threshold_; }
    /// An origin whose largest |coordinate| is above this is far.
    float threshold() const { return threshold_; }

    /// The frame of a far ray, or nullopt when its segment misses the scene's box (nothing
    /// can be hit). In double: the float inputs are exact there.
    std::optional<NearFrame> near_frame(const Ray& r) const {
        double t0 = r.tnear, t1 = r.tfar;
        for (int a = 0; a < 3; ++a) {
            const double o = r.org[a], d = r.dir[a];
            if (d == 0.0) {
                if (o < lo_[a] || o > hi_[a]) return std::nullopt;
                continue;
            }
            double ta = (lo_[a] - o) / d, tb = (hi_[a] - o) / d;
            if (ta > tb) std::swap(ta, tb);
            t0 = std::max(t0, ta);
            t1 = std::min(t1, tb);
        }
        if (!(t0 <= t1)) return std::nullopt;
        NearFrame w;
        w.shift = float_at_most(t0);
        // The start point in double is exact up to one rounding of the result (the product
        // of two floats is exact), so its float has the error of a point near the scene.
        for (int a = 0; a < 3; ++a) w.ray.org[a] = float(double(r.org[a]) + double(w.shift) * double(r.dir[a]));
        w.ray.dir = r.dir;
        w.ray.tnear = 0.0f;
        const double end = double(r.tfar) - w.shift;
        w.ray.tfar = std::isfinite(r.tfar) ? float_at_least(end + std::fabs(end) * 0x1p-52) : r.tfar;
        return w;
    }

    /// The largest float <= x and the smallest float >= x.
    static float float_at_most(double x) {
        const float f = float(x);
        return double(f) > x ? std::nextafter(f, -std::numeric_limits<float>::infinity()) : f;
    }
    static float float_at_least(double x) {
        const float f = float(x);
        return double(f) < x ? std::nextafter(f, std::numeric_limits<float>::infinity()) : f;
    }

private:
    float threshold_ = std::numeric_limits<float>::infinity();
    double lo_[3] = {0, 0, 0}, hi_[3] = {0, 0, 0};
};

}  // namespace lsb
