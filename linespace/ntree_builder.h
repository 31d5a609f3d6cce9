#pragma once
/// Builds the N-tree top-down, level by level, in parallel (oneTBB); only leaves hold
/// candidates (paper, section 3.1). Primitives are binned into a child with the exact
/// overlap tests of overlap.h on the child's box enlarged by binning_margin(scene.bounds).
#include <cstdint>
#include <string>

#include "core/scene.h"
#include "linespace/ntree_node.h"

namespace lsb {

/// A node is subdivided while its depth is below d and it holds more than this many
/// primitives ("d is the maximal depth, not always needed", paper section 4). Each split
/// costs N^3 child cells, so splitting a handful of primitives (or primitives larger than the
/// children) multiplies references and steps for little gain. Measured on the bunny, primary
/// rays: at N=9,d=3 a threshold of 4 makes 21,590 inner nodes and 3.4M references and traces
/// about 1.3x slower than 16 (636 inner nodes, 0.3M references); 12..32 is flat for N=5..10.
/// A node whose children would be narrower than twice the binning margin is not split either
/// (below that, every primitive lands in the neighbours as well).
inline constexpr std::uint32_t kDefaultMaxLeafPrims = 16;

struct NTreeBuildConfig {
    int n = 8;
    int max_depth = 3;
    std::uint32_t max_leaf_prims = kDefaultMaxLeafPrims;
    /// Budget check (0: none). The structure's other parts (the mask atlas, one line space
    /// per inner node) are charged through the fields below so that the build is
    /// refused before they are allocated.
    std::uint64_t memory_budget_bytes = 0;
    std::uint64_t reserved_bytes = 0;          ///< bytes the structure holds besides the tree
    std::string reserved_what;                 ///< what they are, for the message
    std::uint64_t extra_bytes_per_inner = 0;   ///< bytes per inner node besides its slots
    std::string spec;                          ///< structure name for error messages
};

/// Bytes an inner node costs in the tree besides its children's slots: its record and its
/// occupancy words.
std::uint64_t ntree_inner_node_bytes(int n);

/// The root box: the scene bounds with a thin or flat axis widened to 1/16 of the largest
/// extent, then enlarged by the binning margin on every side so that every point a float
/// hit can be computed at lies strictly inside.
Aabb ntree_root_box(const Aabb& scene_bounds);

/// Throws InputError (message with the estimate) when the budget is exceeded, before the
/// memory is allocated, checked again level by level as the tree grows.
NTree build_ntree(const Scene& scene, const NTreeBuildConfig& config);

}  // namespace lsb
