#pragma once
/// The one leaf loop of every in-house structure (grid, octree, N-tree, line space): what a
/// walk does with the slots of a cell or leaf it reaches (core/leaf_blocks.h), and the per-ray
/// loop around the walk. The structures know cells and nodes only; this is where a candidate becomes a
/// primitive test, so a primitive test (and its counter) means the same for all of them.
#include <algorithm>
#include <bit>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "core/accel.h"
#include "core/cache_sim.h"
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

/// The counting pass's record of one ray: the leaf loop's parts and the distinct 64-byte lines
/// of the structure the walk and the leaves read (TraceCounters). Walks report their reads
/// with touch(); lines are collected per ray and counted once at its end.
class PartTally {
public:
    PartTally(const Scene& scene, std::vector<std::uintptr_t>& lines)
        : triangle_count_(scene.triangle_count()), lines_(lines) {}

    void begin_ray() {
        counts = {};
        lines_.clear();
    }
    void touch(const void* p, std::size_t bytes) {
        const auto a = reinterpret_cast<std::uintptr_t>(p);
        for (std::uintptr_t line = a / 64; line <= (a + bytes - 1) / 64; ++line) lines_.push_back(line);
    }
    /// A pre-tested block: its ids and the rows the pre-test loads (9 for triangles, 4 for spheres).
    void block(const PrimBlock& b, std::uint32_t kept) {
        ++counts.blocks;
        counts.lanes_kept += std::uint64_t(std::popcount(kept));
        bool triangles = false;
        for (std::uint32_t id : b.id) triangles |= id != kNoHit && id < triangle_count_;
        counts.sphere_blocks += !triangles;
        touch(&b, sizeof b.id + (triangles ? 9 : 4) * sizeof b.row[0]);
    }
    /// Adds the ray's counts, with its distinct lines and their simulated misses, to `sum`.
    void end_ray(TraceCounters& sum) {
        std::sort(lines_.begin(), lines_.end());
        lines_.erase(std::unique(lines_.begin(), lines_.end()), lines_.end());
        counts.cache_lines = lines_.size();
        SimulatedCaches& caches = SimulatedCaches::of_pass(counting_pass());
        for (std::size_t i = 0; i < lines_.size(); ++i) {
            const bool counted = i == 0 || lines_[i - 1] + 1 != lines_[i];  // else prefetched with the one before
            const bool tiny = caches.tiny.miss(lines_[i]), small = caches.small.miss(lines_[i]);
            const bool large = caches.large.miss(lines_[i]);
            counts.misses_32k += counted && tiny;
            counts.misses_512k += counted && small;
            counts.misses_16m += counted && large;
        }
        sum += counts;
    }

    TraceCounters counts;

private:
    std::uint64_t triangle_count_;
    std::vector<std::uintptr_t>& lines_;
};

/// The counting pass's record of one walk through a grid of cells (a grid, an N-tree node):
/// at its end, what a free and perfect skip would have saved of it (TraceCounters).
struct WalkTally {
    std::uint32_t cells = 0;           ///< cells stepped
    std::uint32_t since_occupied = 0;  ///< empty cells stepped since the last non-empty one
    bool met_occupied = false;         ///< a non-empty cell was stepped

    void step(bool occupied) {
        ++cells;
        met_occupied |= occupied;
        since_occupied = occupied ? 0 : since_occupied + 1;
    }
    /// The walk left its node: all of it was skippable when it met nothing, else its tail.
    void end(TraceCounters& sum) const {
        if (!met_occupied) sum.skippable_cells += cells, ++sum.skippable_walks;
        else sum.tail_cells += since_occupied;
    }
};

/// What the closest-hit and any-hit leaves share: the ray, its pre-test, the mailboxes, and in
/// the counting pass the ray's tally.
template <bool kCount>
class LeafLoop {
public:
    static constexpr bool kCounting = kCount;

    LeafLoop(const Scene& scene, const LeafData& leaf, const PreparedRay& ray, PartTally* tally)
        : scene_(scene), leaf_(leaf), ray_(ray), filter_(scene, ray), tally_(tally) {}

    /// A walk read `bytes` of its structure at `p` (counting pass only).
    void touch(const void* p, std::size_t bytes) {
        if constexpr (kCount) tally_->touch(p, bytes);
    }
    std::uint64_t prim_tests() const { return prim_tests_; }

protected:
    /// first_possible_hit on slots [first, first + count), tallied in the counting pass;
    /// `test` is called on kept lanes not met before and counts as an exact test.
    template <class Test>
    std::uint64_t test_slots(std::uint64_t first, std::uint64_t count, Test&& test) {
        auto unmet = [&](const PrimBlock& block, std::uint32_t lane) {
            if (mailbox_.seen(block.id[lane])) return false;
            if constexpr (kCount) {
                ++tally_->counts.exact_tests;
                tally_->counts.sphere_exact_tests += scene_.is_sphere(block.id[lane]);
            }
            return test(block, lane);
        };
        if constexpr (kCount) {
            if (count == 0) ++tally_->counts.empty_cells;
            else ++tally_->counts.leaf_visits;
            return first_possible_hit(filter_, leaf_, first, count, unmet, *tally_);
        } else {
            return first_possible_hit(filter_, leaf_, first, count, unmet);
        }
    }
    /// prim_tests: the first meetings among `count` slots from `first`.
    void count_prim_tests(std::uint64_t first, std::uint64_t count) {
        if constexpr (kCount) prim_tests_ += count_first_meetings(counted_, leaf_, first, count);
    }

    const Scene& scene_;
    const LeafData& leaf_;
    const PreparedRay& ray_;

private:
    const CandidateFilter filter_;
    PartTally* tally_;
    Mailbox mailbox_;
    Mailbox counted_;  ///< the counting pass's own: prim_tests counts first meetings
    std::uint64_t prim_tests_ = 0;
};

/// Closest hit through the shared update_closest (tie rule of ray.h). A leaf answers "stop
/// the walk?": yes once the best t is <= the t at which the ray leaves the cell, since every
/// primitive hit before that point was binned, with the margin, into a cell already visited.
template <bool kCount>
class ClosestHitLeaves : public LeafLoop<kCount> {
public:
    static constexpr bool kAnyHit = false;

    ClosestHitLeaves(const Scene& scene, const LeafData& leaf, const PreparedRay& ray, PartTally* tally = nullptr)
        : LeafLoop<kCount>(scene, leaf, ray, tally) {}

    /// Tests the primitives of slots [first, first + count); true: stop the walk.
    bool operator()(std::uint64_t first, std::uint64_t count, float t_exit) {
        this->count_prim_tests(first, count);
        this->test_slots(first, count, [&](const PrimBlock& block, std::uint32_t lane) {
            update_closest(this->scene_, block, lane, this->ray_, hit_);
            return false;
        });
        return hit_.t <= t_exit;
    }

    /// The walk may stop before a cell entered at t >= best_t(): nothing there is closer.
    float best_t() const { return hit_.t; }
    const Hit& hit() const { return hit_; }

private:
    Hit hit_;
};

/// Any hit in [tnear, tfar]: a leaf stops the walk at the first hit.
template <bool kCount>
class AnyHitLeaves : public LeafLoop<kCount> {
public:
    static constexpr bool kAnyHit = true;

    AnyHitLeaves(const Scene& scene, const LeafData& leaf, const PreparedRay& ray, PartTally* tally = nullptr)
        : LeafLoop<kCount>(scene, leaf, ray, tally) {}

    /// Tests the primitives of slots [first, first + count); true: hit, stop the walk.
    bool operator()(std::uint64_t first, std::uint64_t count, float /*t_exit*/) {
        const Ray& r = this->ray_.ray;
        const std::uint64_t hit_at = this->test_slots(first, count, [&](const PrimBlock& block, std::uint32_t lane) {
            float t;
            return intersect_block_lane(this->scene_, block, lane, this->ray_, r.tnear, r.tfar, t);
        });
        occluded_ = hit_at < first + count;
        this->count_prim_tests(first, occluded_ ? hit_at - first + 1 : count);  // the candidates up to the hit
        return occluded_;
    }

    float best_t() const { return std::numeric_limits<float>::infinity(); }
    bool occluded() const { return occluded_; }
    /// For an approximate walk that decides without a primitive test.
    void mark_occluded() { occluded_ = true; }

private:
    bool occluded_ = false;
};

/// The per-ray loops. `walk(ray, leaves, counters)` visits the cells or nodes along the ray,
/// hands each non-empty one to `leaves` until it says stop, and adds its own counters (node
/// visits, line-space lookups) when kCount; the loop adds the primitive tests.
template <bool kCount, class Walk>
void closest_hits(const Scene& scene, const LeafData& leaf, std::span<const Ray> rays, std::span<Hit> hits,
                  TraceCounters* counters, Walk&& walk) {
    TraceCounters sum;
    std::vector<std::uintptr_t> lines;
    PartTally tally(scene, lines);
    for (std::size_t i = 0; i < rays.size(); ++i) {
        const PreparedRay pr(scene, rays[i]);
        if constexpr (kCount) tally.begin_ray();
        ClosestHitLeaves<kCount> leaves(scene, leaf, pr, &tally);
        walk_ray(pr, leaves, sum, walk);  // far rays: DESIGN.md, "Far rays"
        hits[i] = leaves.hit();
        if constexpr (kCount) sum.prim_tests += leaves.prim_tests(), tally.end_ray(sum);
    }
    if constexpr (kCount) *counters += sum;
}

template <bool kCount, class Walk>
void any_hits(const Scene& scene, const LeafData& leaf, std::span<const Ray> rays, std::span<std::uint8_t> occluded,
              TraceCounters* counters, Walk&& walk) {
    TraceCounters sum;
    std::vector<std::uintptr_t> lines;
    PartTally tally(scene, lines);
    for (std::size_t i = 0; i < rays.size(); ++i) {
        const PreparedRay pr(scene, rays[i]);
        if constexpr (kCount) tally.begin_ray();
        AnyHitLeaves<kCount> leaves(scene, leaf, pr, &tally);
        walk_ray(pr, leaves, sum, walk);  // far rays: DESIGN.md, "Far rays"
        occluded[i] = leaves.occluded() ? 1 : 0;
        if constexpr (kCount) sum.prim_tests += leaves.prim_tests(), tally.end_ray(sum);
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
