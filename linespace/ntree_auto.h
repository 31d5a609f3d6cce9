#pragma once
/// `auto=1`: the N-tree's N and where it stops splitting chosen at build time by the cost
/// model of ntree_builder.h (DESIGN.md, "auto=1: the cost model"). Each N from kAutoMinN to
/// the structure's N is built over a sample of the primitives and priced; the cheapest is
/// built over all of them. Nodes split while the model says it pays, down to d at most.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/scene.h"
#include "linespace/ntree_builder.h"

namespace lsb {

inline constexpr int kAutoMinN = 4;
/// Candidate trees are built over about this many primitives (every k-th of the scene's).
inline constexpr std::uint32_t kAutoSamplePrims = 16384;
/// A candidate whose references outgrow this many per primitive of the sample is dropped
/// (priced +inf): it bounds the choice's time (on the dragon, N=4..6 took 1.4 of 1.6 s).
inline constexpr std::uint32_t kAutoMaxRefsPerPrim = 16;

struct NTreeAutoChoice {
    int n = 0;
    std::uint32_t sample_stride = 1;
    std::vector<std::pair<int, double>> tried;  ///< (N, modelled ns per ray) of every candidate
    /// "N=7,of=4..12,modelled_ns=53.1,sample=1/4": for accel_settings.
    std::string settings() const;
};

/// The N of the cheapest candidate in [kAutoMinN, base.n] (base.n itself when it is smaller),
/// each built as `base` says with by_cost on (its budget check too) over the sample; base.n
/// when every candidate is dropped.
NTreeAutoChoice choose_ntree_n(const Scene& scene, const NTreeBuildConfig& base);

}  // namespace lsb
