#include "linespace/ntree_auto.h"

#include <algorithm>
#include <cstdio>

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

NTreeAutoChoice choose_ntree_n(const Scene& scene, const NTreeBuildConfig& base) {
    NTreeAutoChoice choice;
    choice.sample_stride = std::max<std::uint32_t>(1, scene.prim_count() / kAutoSamplePrims);
    NTreeBuildConfig candidate = base;
    candidate.by_cost = true;
    candidate.sample_stride = choice.sample_stride;
    double best = 0;
    for (int n = std::min(kAutoMinN, base.n); n <= base.n; ++n) {
        candidate.n = n;
        const double cost = ntree_model_cost(build_ntree(scene, candidate), base.costs, choice.sample_stride);
        choice.tried.emplace_back(n, cost);
        if (choice.n == 0 || cost < best) choice.n = n, best = cost;
    }
    return choice;
}

}  // namespace lsb
