#pragma once
/// What the grid and the octree do with the primitive ids of one cell or leaf: the leaf
/// callback of their traversals, so neither structure knows what a triangle is. Both
/// callbacks answer "stop the walk?" given the t at which the ray leaves the cell.
#include <cstdint>
#include <span>

#include "core/accel.h"
#include "core/candidate_filter.h"
#include "core/primitive.h"

namespace lsb {

/// A direct-mapped cache of the last primitives tested by one ray (mailboxing without any
/// per-primitive state): skipping a primitive already tested cannot change the answer,
/// because the shared intersector is deterministic and the closest-hit interval only shrinks.
class RecentlyTested {
public:
    RecentlyTested() {
        for (auto& slot : slots_) slot = kNoHit;
    }
    /// True when `prim` was tested already; otherwise records it.
    bool seen(std::uint32_t prim) {
        std::uint32_t& slot = slots_[prim & (kSlots - 1)];
        if (slot == prim) return true;
        slot = prim;
        return false;
    }

private:
    static constexpr std::uint32_t kSlots = 16;
    std::uint32_t slots_[kSlots];
};

/// Closest hit through the shared `update_closest` (tie rule of ray.h). The walk may stop
/// once the best t is <= the cell's exit t: every primitive hit before that point was binned,
/// with the margin, into a cell already visited (or this one).
template <bool kCount>
struct ClosestHitCandidates {
    const Scene& scene;
    const PreparedRay& ray;
    const CandidateFilter filter;
    Hit hit;
    RecentlyTested recent;
    RecentlyTested counted;  ///< the counting pass's own: prim_tests counts first meetings
    std::uint64_t prim_tests = 0;

    ClosestHitCandidates(const Scene& s, const PreparedRay& r) : scene(s), ray(r), filter(s, r) {}

    bool operator()(const std::uint32_t* begin, const std::uint32_t* end, float t_exit) {
        const auto count = std::uint32_t(end - begin);
        if constexpr (kCount)
            for (const std::uint32_t* p = begin; p != end; ++p) prim_tests += !counted.seen(*p);
        first_possible_hit(filter, begin, count, [&](std::uint32_t prim) {
            if (!recent.seen(prim)) update_closest(scene, prim, ray, hit);
            return false;
        });
        return hit.t <= t_exit;
    }
};

/// Any hit in [tnear, tfar]: the walk stops at the first one.
template <bool kCount>
struct AnyHitCandidates {
    const Scene& scene;
    const PreparedRay& ray;
    const CandidateFilter filter;
    bool occluded = false;
    RecentlyTested recent;
    RecentlyTested counted;  ///< the counting pass's own: prim_tests counts first meetings
    std::uint64_t prim_tests = 0;

    AnyHitCandidates(const Scene& s, const PreparedRay& r) : scene(s), ray(r), filter(s, r) {}

    bool operator()(const std::uint32_t* begin, const std::uint32_t* end, float /*t_exit*/) {
        const auto count = std::uint32_t(end - begin);
        const std::uint32_t hit_at = first_possible_hit(filter, begin, count, [&](std::uint32_t prim) {
            float t;
            return !recent.seen(prim) && intersect_primitive(scene, prim, ray, ray.ray.tnear, ray.ray.tfar, t);
        });
        if constexpr (kCount)  // the candidates up to the hit
            for (std::uint32_t i = 0; i < count && i <= hit_at; ++i) prim_tests += !counted.seen(begin[i]);
        occluded = hit_at < count;
        return occluded;
    }
};

/// The per-ray loop the grid and the octree share: `walk(ray, candidates)` visits the cells
/// (nodes) along the ray and returns how many it entered; counters are summed only in the
/// counting pass (kCount).
template <bool kCount, class Walk>
void closest_hits(const Scene& scene, std::span<const Ray> rays, std::span<Hit> hits, TraceCounters* counters,
                  Walk walk) {
    TraceCounters sum;
    for (std::size_t i = 0; i < rays.size(); ++i) {
        const PreparedRay pr(rays[i]);
        ClosestHitCandidates<kCount> candidates(scene, pr);
        sum.node_visits += walk(rays[i], candidates);
        hits[i] = candidates.hit;
        sum.prim_tests += candidates.prim_tests;
    }
    if constexpr (kCount) *counters += sum;
}

template <bool kCount, class Walk>
void any_hits(const Scene& scene, std::span<const Ray> rays, std::span<std::uint8_t> occluded,
              TraceCounters* counters, Walk walk) {
    TraceCounters sum;
    for (std::size_t i = 0; i < rays.size(); ++i) {
        const PreparedRay pr(rays[i]);
        AnyHitCandidates<kCount> candidates(scene, pr);
        sum.node_visits += walk(rays[i], candidates);
        occluded[i] = candidates.occluded ? 1 : 0;
        sum.prim_tests += candidates.prim_tests;
    }
    if constexpr (kCount) *counters += sum;
}

}  // namespace lsb
