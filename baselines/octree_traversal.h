#pragma once
/// Closest-hit and any-hit queries on an Octree: the parametric top-down traversal of
/// Revelles, Urena & Lastra (2000), "An efficient parametric algorithm for octree traversal".
#include <cstdint>
#include <span>

#include "baselines/octree.h"
#include "core/accel.h"

namespace lsb {

/// Closest hit per ray, bit-identical to the brute-force reference (same prim, same t).
/// `counters` may be null; then nothing is counted (a separate instantiation, no overhead).
void octree_intersect(const Octree& tree, const Scene& scene, std::span<const Ray> rays, std::span<Hit> hits,
                      TraceCounters* counters);

/// occluded[i] = 1 when any primitive is hit in [tnear, tfar].
void octree_occluded(const Octree& tree, const Scene& scene, std::span<const Ray> rays,
                     std::span<std::uint8_t> occluded, TraceCounters* counters);

}  // namespace lsb
