#pragma once
/// One batch of one structure checked against Embree, ray by ray (HARNESS.md, "Exactness"):
/// the core that 'lsbench verify' and 'lsbench sweep' share.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "harness/exactness.h"
#include "harness/results_csv.h"
#include "harness/trace.h"
#include "rays/batch_file.h"

namespace lsb {

struct Tally {
    std::uint64_t mismatches = 0, ties = 0;
    /// An approximate structure (Accel::approximate) is not held to the exactness rule: its
    /// error is counted instead, and mismatches and ties stay 0.
    bool approximate = false;
    std::uint64_t false_occlusions = 0;    ///< it says blocked, Embree does not
    std::uint64_t false_visibilities = 0;  ///< it says visible, Embree finds a hit
};

/// "12 mismatches, 3 ties", or for an approximate structure "approximate: 120 false occlusions
/// (0.52 %), 0 false visibilities (0.00 %)".
std::string tally_text(const Tally& tally, std::size_t rays);
/// The tally's columns of a result row, and its status (mismatch or ok).
void set_tally(ResultRow& row, const Tally& tally);

/// Refuses (InputError) a batch an approximate structure cannot answer: closest-hit batches.
void check_answerable(const Accel& accel, const std::string& who, BatchKind kind);

/// Embree's answers for one batch, traced once and compared against every structure.
struct ReferenceAnswers {
    std::vector<Hit> hits;               ///< closest-hit batches (primary, bounceK)
    std::vector<std::uint8_t> occluded;  ///< the shadow batch
};
ReferenceAnswers trace_reference(const Accel& reference, const RayBatch& batch, const TraceableRays& rays,
                                 int threads);

/// Closest hits against the reference's, ray by ray; the first few mismatches go to stderr,
/// naming `who`, with both answers.
Tally compare_closest_batch(const Scene& scene, const ExactnessRule& rule, const RayBatch& batch,
                            const std::vector<Hit>& ours, const std::vector<Hit>& ref, const std::string& who);
/// Occlusion answers against the reference's; where they differ, the occluding side's closest
/// hit decides a tie: our_occluder(i) for ours, the reference's own for the reference.
Tally compare_occluded_batch(const Scene& scene, const ExactnessRule& rule, const RayBatch& batch,
                             const std::vector<std::uint8_t>& ours, const std::vector<std::uint8_t>& ref,
                             const std::function<Hit(std::size_t)>& our_occluder, const Accel& reference,
                             const std::string& who);

/// Traces `accel` over the batch and compares every ray with the reference; the first few
/// mismatches go to stderr, naming `who`. The counting pass (count_trace, in `cache` state) sums
/// into `counters`, with the verifying trace as its warm-up.
Tally verify_batch(const Scene& scene, const ExactnessRule& rule, const RayBatch& batch, const TraceableRays& rays,
                   const Accel& accel, const Accel& reference, const ReferenceAnswers& answers, int threads,
                   TraceCounters& counters, const std::string& who, CacheState cache = CacheState::warm);

}  // namespace lsb
