#pragma once
/// The walk of a far ray in its near frame (core/far_ray.h; DESIGN.md, "Far rays"): the walk
/// steps through cells in the frame's parameter, the leaves test primitives on the prepared
/// ray, and every stop decision is taken in the ray's own parameter with directed rounding.
#include <cmath>
#include <cstdint>
#include <limits>

#include "core/accel.h"
#include "core/primitive.h"

namespace lsb {

/// The leaves of a walk made in a near frame. The walk's t are the ray's minus `shift`; a
/// stop must hold for every primitive not reached yet, whose float t may round to the best
/// one's and win on its smaller id: so the walk stops only once the next float above the best
/// t is at or before the exit, compared in the ray's parameter.
template <class Leaves>
class NearFrameLeaves {
public:
    static constexpr bool kAnyHit = Leaves::kAnyHit;
    static constexpr bool kCounting = Leaves::kCounting;

    NearFrameLeaves(Leaves& leaves, float shift) : leaves_(leaves), shift_(shift) {}

    bool operator()(std::uint64_t first, std::uint64_t count, float t_exit) {
        // -inf: the leaves never stop on t by themselves; only an any-hit stops here.
        const bool hit = leaves_(first, count, -std::numeric_limits<float>::infinity());
        if constexpr (kAnyHit) return hit;
        return above_best() <= at_most(double(shift_) + double(t_exit));
    }

    /// An approximate any-hit walk's decision (linespace:...,approx=L).
    void mark_occluded() { leaves_.mark_occluded(); }
    void touch(const void* p, std::size_t bytes) { leaves_.touch(p, bytes); }

    /// A walk may stop before a cell entered at t_in >= best_t(): then above_best() <= shift + t_in.
    float best_t() const {
        if constexpr (kAnyHit) return std::numeric_limits<float>::infinity();
        return FarRays::float_at_least(at_least(above_best() - double(shift_)));
    }

private:
    // One double operation rounds by at most 2^-53 of its result: these bound the exact value.
    static double at_most(double x) { return x - std::fabs(x) * 0x1p-52; }
    static double at_least(double x) { return x + std::fabs(x) * 0x1p-52; }

    double above_best() const {
        const float t = leaves_.best_t();
        return std::isfinite(t) ? double(std::nextafter(t, std::numeric_limits<float>::infinity())) : double(t);
    }

    Leaves& leaves_;
    float shift_;
};

/// walk(pr, leaves, sum) for a ray near the scene; for a far one, the walk of its near frame
/// (none when its segment misses the scene's box: nothing can be hit).
template <class Leaves, class Walk>
void walk_ray(const PreparedRay& pr, Leaves& leaves, TraceCounters& sum, Walk& walk) {
    if (!pr.far) {
        walk(pr, leaves, sum);
        return;
    }
    if (pr.misses_scene) return;
    NearFrameLeaves<Leaves> near(leaves, pr.shift);
    walk(PreparedRay(pr.frame), near, sum);
}

}  // namespace lsb
