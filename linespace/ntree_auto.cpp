#include "linespace/ntree_auto.h"

#include <algorithm>
#include <cstdio>
#include <limits>
#include <optional>

namespace lsb {

std::string NTreeAutoChoice::settings() const {
    double cost = 0;
    for (const auto& [n_tried, c] : tried)
        if (n_tried == n) cost = c;
    const int lo = tried.empty() ? n : tried.front().first, hi = tried.empty() ? n : tried.back().first;
    char text[160];
    std::snprintf(text, sizeof text, "auto_N=%d,auto_tried=%d..%d,auto_modelled_ns=%.1f,auto_sample=1/%u", n, lo, hi,
                  cost, sample_stride);
    return text;
}

namespace {

struct CandidateTooBig {};

/// The candidate's tree, or nothing when its references outgrow kAutoMaxRefsPerPrim per
/// primitive of the sample (the build stops at the level where they do).
std::optional<NTree> build_candidate(const Scene& scene, NTreeBuildConfig config) {
    const std::uint64_t limit = std::uint64_t(kAutoMaxRefsPerPrim) * (scene.prim_count() / config.sample_stride + 1);
    config.check_budget = [outer = config.check_budget, limit](const NTreeSize& size) {
        if (outer) outer(size);
        if (size.prim_ids > limit) throw CandidateTooBig{};
    };
    try {
        return build_ntree(scene, config);
    } catch (const CandidateTooBig&) {
        return std::nullopt;
    }
}

}  // namespace

NTreeAutoChoice choose_ntree_n(const Scene& scene, const NTreeBuildConfig& base) {
    NTreeAutoChoice choice;
    choice.sample_stride = std::max<std::uint32_t>(1, scene.prim_count() / kAutoSamplePrims);
    NTreeBuildConfig candidate = base;
    candidate.by_cost = true;
    candidate.sample_stride = choice.sample_stride;
    double best = std::numeric_limits<double>::infinity();
    for (int n = std::min(kAutoMinN, base.n); n <= base.n; ++n) {
        candidate.n = n;
        const std::optional<NTree> tree = build_candidate(scene, candidate);
        const double cost = tree ? ntree_model_cost(*tree, base.costs, choice.sample_stride)
                                 : std::numeric_limits<double>::infinity();
        choice.tried.emplace_back(n, cost);
        if (cost < best) choice.n = n, best = cost;
    }
    if (choice.n == 0) choice.n = base.n;  // every candidate dropped
    return choice;
}

}  // namespace lsb
