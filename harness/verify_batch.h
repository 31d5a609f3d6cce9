#pragma once
/// One batch of one structure checked against Embree, ray by ray (HARNESS.md, "Exactness"):
/// the core that 'lsbench verify' and 'lsbench sweep' share.
#include <cstdint>
#include <string>
#include <vector>

#include "harness/exactness.h"
#include "harness/trace.h"
#include "rays/batch_file.h"

namespace lsb {

struct Tally {
    std::uint64_t mismatches = 0, ties = 0;
};

/// Embree's answers for one batch, traced once and compared against every structure.
struct ReferenceAnswers {
    std::vector<Hit> hits;               ///< closest-hit batches (primary, bounceK)
    std::vector<std::uint8_t> occluded;  ///< the shadow batch
};
ReferenceAnswers trace_reference(const Accel& reference, const RayBatch& batch, const TraceableRays& rays,
                                 int threads);

/// Traces `accel` over the batch, summing into `counters` (this is the counting pass), and
/// compares every ray with the reference. The first few mismatches go to stderr, naming `who`.
Tally verify_batch(const Scene& scene, const ExactnessRule& rule, const RayBatch& batch, const TraceableRays& rays,
                   const Accel& accel, const Accel& reference, const ReferenceAnswers& answers, int threads,
                   TraceCounters& counters, const std::string& who);

}  // namespace lsb
