#pragma once
/// Builds an Octree over a scene: top-down in parallel (oneTBB), exact conservative binning,
/// then flattened into the compact node array of octree.h.
#include "baselines/octree.h"
#include "core/accel.h"
#include "core/scene.h"

namespace lsb {

struct OctreeConfig {
    int depth = 8;      ///< maximum depth, root = 0 (1..kMaxOctreeDepth)
    int leaf_size = 8;  ///< a node is split only while it holds more primitives than this
};

/// Throws InputError when the tree grows past
/// options.memory_budget_bytes (when non-zero) or 2^32 - 1 primitive references.
Octree build_octree(const Scene& scene, const OctreeConfig& config, const BuildOptions& options);

}  // namespace lsb
