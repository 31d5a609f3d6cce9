#pragma once
/// Builds the N-tree top-down, level by level, in parallel (oneTBB); only leaves hold
/// candidates (paper, section 3.1). Primitives are binned into a child with the exact
/// overlap tests of overlap.h on the child's box enlarged by binning_margin(scene.bounds).
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "core/scene.h"
#include "linespace/ntree_node.h"

namespace lsb {

/// A node is subdivided while its depth is below d and it holds more than this many
/// primitives ("d is the maximal depth, not always needed", paper section 4); the measured
/// choice is in DESIGN.md, "The N-tree". A node whose children would be narrower than twice
/// the binning margin is not split either.
inline constexpr std::uint32_t kDefaultMaxLeafPrims = 128;

/// A lower bound of a tree's size while it grows: what its nodes, slots and ids will take.
struct NTreeSize {
    int n = 0;
    std::uint64_t inner_nodes = 0, child_slots = 0, prim_ids = 0;
    std::uint64_t bytes() const;
    /// "636 inner nodes 92.5 KiB, 4,000 child slots ..., 80,000 primitive ids ...".
    std::string parts() const;
};

/// The structure's memory budget as the tree sees it: `check` is called with a lower bound
/// of the tree's size before each level is allocated and throws (InputError) to refuse the
/// build. A structure built on the tree (the line space) charges its own parts there too.
using NTreeBudgetCheck = std::function<void(const NTreeSize&)>;

/// The cost model `auto=1` builds by (DESIGN.md, "auto=1: the cost model"): ns a ray spends
/// in each part of a walk, from the committed calibration (results/explain/calibration.csv,
/// a walk and a cell at coherence 1/2; a primitive as an eighth of a SIMD block plus 2 % of an
/// exact test, the share the counters show).
struct NTreeCosts {
    double walk = 22.4;  ///< an inner node's walk begun
    double cell = 9.1;   ///< a cell stepped
    double leaf = 5.0;   ///< a non-empty leaf handed to the leaf loop
    double prim = 1.6;   ///< a primitive of that leaf
    /// A 64-byte line missed by a 512 KiB cache (held by 16 MiB) and by a 16 MiB one: a walk
    /// and a leaf each read about one line more, missed as often as the tree outgrows them.
    double miss_512k = 52.7, miss_16m = 143.6;
};

/// The expected miss cost of one line read from a tree of `bytes`: the share of the tree each
/// cache level cannot hold, times its miss.
double ntree_line_cost(const NTreeCosts& costs, double bytes);

struct NTreeBuildConfig {
    int n = 8;
    int max_depth = 3;
    std::uint32_t max_leaf_prims = kDefaultMaxLeafPrims;
    /// Split a node while the cost model says its children cost a ray less than the leaf
    /// would, instead of above max_leaf_prims (max_depth stays a cap): auto=1.
    bool by_cost = false;
    NTreeCosts costs;
    /// Build over every k-th primitive only, each counted as k (auto=1's candidate trees).
    std::uint32_t sample_stride = 1;
    /// Every inner node stores all N^3 child records, empty ones included, as a pointer-based
    /// N-tree does (the paper's); the walk then reads a cell's record to learn it is empty.
    bool dense = false;
    Aabb room = Aabb::empty();      ///< the root box covers it too (BuildOptions::room)
    NTreeBudgetCheck check_budget;  ///< empty: no budget
};

/// The check for a structure that is the tree alone: refuses with over_budget(structure, ...)
/// once the tree's bytes exceed `budget` (0: never).
NTreeBudgetCheck ntree_budget(const std::string& structure, std::uint64_t budget);

/// Bytes an inner node costs in the tree besides its children's slots: its record and its
/// occupancy words.
std::uint64_t ntree_inner_node_bytes(int n);

/// The root box: the scene bounds with a thin or flat axis widened to 1/16 of the largest
/// extent, then enlarged by the binning margin on every side so that every point a float
/// hit can be computed at lies strictly inside.
Aabb ntree_root_box(const Aabb& scene_bounds);

/// The primitives of the non-empty children of one node, as ranges of one array: child
/// cells[k] holds prims[offsets[k], offsets[k + 1]). Sparse nodes cost their children only.
struct ChildBins {
    std::vector<std::uint32_t> cells;    ///< ascending
    std::vector<std::uint32_t> offsets;  ///< cells.size() + 1
    std::vector<std::uint32_t> prims;
};

/// Bins primitives into the N^3 children of `node` whose boxes, enlarged by `margin`, they
/// overlap: the binning of build_ntree, stable (each child keeps the order of `prims`), for a
/// tree updated in place too (ntree_update.h).
ChildBins bin_into_children(const Scene& scene, const NTreeNode& node, int n, float margin,
                            std::span<const std::uint32_t> prims);

/// Calls config.check_budget before the tree is allocated and level by level as it grows
/// (binning stops early once the references alone exceed it).
NTree build_ntree(const Scene& scene, const NTreeBuildConfig& config);

/// The cost model's ns per ray that enters the root: every inner node's walk and the N cells
/// a line crosses on average, every leaf and its primitives (each counted `count_scale`
/// times), weighted by the chance S(box) / S(root) that a line through the root meets it;
/// a walk and a leaf also pay a line's miss in proportion to how far the tree's bytes (times
/// `count_scale`) outgrow 512 KiB and 16 MiB.
double ntree_model_cost(const NTree& tree, const NTreeCosts& costs, double count_scale = 1);

}  // namespace lsb
