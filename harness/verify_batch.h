#pragma once
/// One batch of one structure checked against Embree, ray by ray (HARNESS.md, "Exactness"):
/// the core that 'lsbench verify' and 'lsbench sweep' share.
#include <cstdint>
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

/// Traces `accel` over the batch and compares every ray with the reference; the first few
/// mismatches go to stderr, naming `who`. The counting pass (count_trace, in `cache` state) sums
/// into `counters`, with the verifying trace as its warm-up.
Tally verify_batch(const Scene& scene, const ExactnessRule& rule, const RayBatch& batch, const TraceableRays& rays,
                   const Accel& accel, const Accel& reference, const ReferenceAnswers& answers, int threads,
                   TraceCounters& counters, const std::string& who, CacheState cache = CacheState::warm);

}  // namespace lsb
