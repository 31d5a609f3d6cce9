#pragma once
/// The one leaf loop of every in-house structure (grid, octree, N-tree, line space): what a
/// walk does with the slots of a cell or leaf it reaches (core/leaf_blocks.h), and the per-ray
/// loop around the walk. The structures know cells and nodes only; this is where a candidate becomes a
/// primitive test, so a primitive test (and its counter) means the same for all of them.
#include <cstdint>
#include <limits>
#include <span>

#include "core/accel.h"
#include "core/candidate_filter.h"
#include "core/near_walk.h"
#include "core/primitive.h"

namespace lsb {

/// The primitives a ray tested last, so that one met again in the next cells or leaves is not
/// tested twice (mailboxing without per-primitive state): 16 slots, direct-mapped by the low
/// bits of the id. Skipping a repeat cannot change a result: the shared intersector is
/// deterministic and the closest-hit interval only shrinks.
class Mailbox {
public:
    Mailbox() {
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

/// The tests a scalar loop with a mailbox makes on `count` slots (first meetings; kNoHit slots
/// are padding): what prim_tests counts, the same for every structure.
inline std::uint64_t count_first_meetings(Mailbox& counted, const LeafData& leaf, std::uint64_t first,
                                          std::uint64_t count) {
    std::uint64_t tests = 0;
    for (std::uint64_t slot = first; slot < first + count; ++slot) {
        const std::uint32_t id = leaf.id(slot);
        tests += id != kNoHit && !counted.seen(id);
    }
    return tests;
}

/// Closest hit through the shared update_closest (tie rule of ray.h). A leaf answers "stop
/// the walk?": yes once the best t is <= the t at which the ray leaves the cell, since every
/// primitive hit before that point was binned, with the margin, into a cell already visited.
template <bool kCount>
class ClosestHitLeaves {
public:
    static constexpr bool kAnyHit = false;
    static constexpr bool kCounting = kCount;

    ClosestHitLeaves(const Scene& scene, const LeafData& leaf, const PreparedRay& ray)
        : scene_(scene), leaf_(leaf), ray_(ray), filter_(scene, ray) {}

    /// Tests the primitives of slots [first, first + count); true: stop the walk.
    bool operator()(std::uint64_t first, std::uint64_t count, float t_exit) {
        if constexpr (kCount) prim_tests_ += count_first_meetings(counted_, leaf_, first, count);
        first_possible_hit(filter_, leaf_, first, count, [&](const PrimBlock& block, std::uint32_t lane) {
            if (!mailbox_.seen(block.id[lane])) update_closest(scene_, block, lane, ray_, hit_);
            return false;
        });
        return hit_.t <= t_exit;
    }

    /// The walk may stop before a cell entered at t >= best_t(): nothing there is closer.
    float best_t() const { return hit_.t; }
    const Hit& hit() const { return hit_; }
    std::uint64_t prim_tests() const { return prim_tests_; }

private:
    const Scene& scene_;
    const LeafData& leaf_;
    const PreparedRay& ray_;
    const CandidateFilter filter_;
    Hit hit_;
    Mailbox mailbox_;
    Mailbox counted_;  ///< the counting pass's own: prim_tests counts first meetings
    std::uint64_t prim_tests_ = 0;
};

/// Any hit in [tnear, tfar]: a leaf stops the walk at the first hit.
template <bool kCount>
class AnyHitLeaves {
public:
    static constexpr bool kAnyHit = true;
    static constexpr bool kCounting = kCount;

    AnyHitLeaves(const Scene& scene, const LeafData& leaf, const PreparedRay& ray)
        : scene_(scene), leaf_(leaf), ray_(ray), filter_(scene, ray) {}

    /// Tests the primitives of slots [first, first + count); true: hit, stop the walk.
    bool operator()(std::uint64_t first, std::uint64_t count, float /*t_exit*/) {
        const std::uint64_t hit_at = first_possible_hit(filter_, leaf_, first, count, [&](const PrimBlock& block, std::uint32_t lane) {
            float t;
            return !mailbox_.seen(block.id[lane]) &&
                   intersect_block_lane(scene_, block, lane, ray_, ray_.ray.tnear, ray_.ray.tfar, t);
        });
        occluded_ = hit_at < first + count;
        if constexpr (kCount)  // the candidates up to the hit
            prim_tests_ += count_first_meetings(counted_, leaf_, first, occluded_ ? hit_at - first + 1 : count);
        return occluded_;
    }

    float best_t() const { return std::numeric_limits<float>::infinity(); }
    bool occluded() const { return occluded_; }
    /// For an approximate walk that decides without a primitive test.
    void mark_occluded() { occluded_ = true; }
    std::uint64_t prim_tests() const { return prim_tests_; }

private:
    const Scene& scene_;
    const LeafData& leaf_;
    const PreparedRay& ray_;
    const CandidateFilter filter_;
    bool occluded_ = false;
    Mailbox mailbox_;
    Mailbox counted_;
    std::uint64_t prim_tests_ = 0;
};

/// The per-ray loops. `walk(ray, leaves, counters)` visits the cells or nodes along the ray,
/// hands each non-empty one to `leaves` until it says stop, and adds its own counters (node
/// visits, line-space lookups) when kCount; the loop adds the primitive tests.
template <bool kCount, class Walk>
void closest_hits(const Scene& scene, const LeafData& leaf, std::span<const Ray> rays, std::span<Hit> hits,
                  TraceCounters* counters, Walk&& walk) {
    TraceCounters sum;
    for (std::size_t i = 0; i < rays.size(); ++i) {
        const PreparedRay pr(scene, rays[i]);
        ClosestHitLeaves<kCount> leaves(scene, leaf, pr);
        walk_ray(pr, leaves, sum, walk);  // far rays: DESIGN.md, "Far rays"
        hits[i] = leaves.hit();
        if constexpr (kCount) sum.prim_tests += leaves.prim_tests();
    }
    if constexpr (kCount) *counters += sum;
}

template <bool kCount, class Walk>
void any_hits(const Scene& scene, const LeafData& leaf, std::span<const Ray> rays, std::span<std::uint8_t> occluded,
              TraceCounters* counters, Walk&& walk) {
    TraceCounters sum;
    for (std::size_t i = 0; i < rays.size(); ++i) {
        const PreparedRay pr(scene, rays[i]);
        AnyHitLeaves<kCount> leaves(scene, leaf, pr);
        walk_ray(pr, leaves, sum, walk);  // far rays: DESIGN.md, "Far rays"
        occluded[i] = leaves.occluded() ? 1 : 0;
        if constexpr (kCount) sum.prim_tests += leaves.prim_tests();
    }
    if constexpr (kCount) *counters += sum;
}

/// closest_hits / any_hits with the counting pass chosen at run time (counters != nullptr).
template <class Walk>
void trace_closest_hits(const Scene& scene, const LeafData& leaf, std::span<const Ray> rays, std::span<Hit> hits,
                        TraceCounters* counters, Walk&& walk) {
    if (counters) closest_hits<true>(scene, leaf, rays, hits, counters, walk);
    else closest_hits<false>(scene, leaf, rays, hits, counters, walk);
}

template <class Walk>
void trace_any_hits(const Scene& scene, const LeafData& leaf, std::span<const Ray> rays,
                    std::span<std::uint8_t> occluded, TraceCounters* counters, Walk&& walk) {
    if (counters) any_hits<true>(scene, leaf, rays, occluded, counters, walk);
    else any_hits<false>(scene, leaf, rays, occluded, counters, walk);
}

}  // namespace lsb
