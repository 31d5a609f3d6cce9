#pragma once
/// Closest-hit and any-hit queries on a UniformGrid: the 3D-DDA of Amanatides & Woo (1987).
#include <cstdint>
#include <span>

#include "baselines/grid.h"
#include "core/accel.h"

namespace lsb {

/// Closest hit per ray, bit-identical to the brute-force reference (same prim, same t).
/// `counters` may be null; then nothing is counted (a separate instantiation, no overhead).
void grid_intersect(const UniformGrid& grid, const Scene& scene, std::span<const Ray> rays, std::span<Hit> hits,
                    TraceCounters* counters);

/// occluded[i] = 1 when any primitive is hit in [tnear, tfar].
void grid_occluded(const UniformGrid& grid, const Scene& scene, std::span<const Ray> rays,
                   std::span<std::uint8_t> occluded, TraceCounters* counters);

}  // namespace lsb
