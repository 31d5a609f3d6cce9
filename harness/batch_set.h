#pragma once
/// The batches of a ray folder that a command works on: which ones, read and put in order.
#include <cstdint>
#include <string>
#include <vector>

#include "harness/ray_order.h"
#include "harness/trace.h"
#include "rays/batch_file.h"

namespace lsb {

/// The kinds named in `names` (all must exist in `dir`), or every batch present in `dir`
/// in workload order when `names` is empty. Throws InputError for an unknown name, a
/// missing folder or file, or a folder without batches.
std::vector<BatchKind> select_batches(const std::string& dir, const std::vector<std::string>& names);
/// Checks every selected batch's header against the scene before any long work starts.
void check_batch_headers(const std::string& dir, const std::vector<BatchKind>& kinds, std::uint64_t scene_hash);

/// A batch as every structure gets it: read once, its traceable rays selected (and put in
/// order) once.
struct LoadedBatch {
    RayBatch batch;
    TraceableRays traceable;              ///< in `order`; traceable.index maps back to batch order
    RayOrder order = RayOrder::recorded;
    double coherence = 0;  ///< batch_coherence of its rays
};
/// A batch as it is traced: its traceable rays selected, its coherence measured.
LoadedBatch loaded_batch(RayBatch batch);
/// Reads the batches `kinds` of a ray folder, checked against the scene hash.
std::vector<LoadedBatch> load_batches(const std::string& dir, const std::vector<BatchKind>& kinds,
                                      std::uint64_t scene_hash);

/// How many rays of `b` accel `got` answers differently from `want`, bit for bit: another
/// primitive or other t bits (closest hit), another flag (any hit).
std::uint64_t answer_differences(const Accel& want, const Accel& got, const LoadedBatch& b, int threads);

/// Puts the traceable rays of `batch` in `order` (sorted: by octant and origin over `bounds`,
/// the scene's), the same for every structure that traces it.
void put_in_order(LoadedBatch& batch, RayOrder order, const Aabb& bounds);

}  // namespace lsb
