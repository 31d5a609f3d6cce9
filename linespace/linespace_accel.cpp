// `ntree` and `linespace`: the Accel wrapper around the N-tree builder, the mask atlas, the
// line-space set-up and the traversal kernel.
#include "linespace/linespace_accel.h"

#include <stdexcept>

#include "core/error.h"
#include "linespace/linespace_builder.h"
#include "linespace/mask_atlas.h"
#include "linespace/ntree_builder.h"
#include "linespace/ntree_traversal.h"

namespace lsb {
namespace {

class NTreeAccel final : public Accel {
public:
    NTreeAccel(int n, int max_depth, bool with_linespace, std::uint32_t max_leaf_prims, int share_percent)
        : n_(n), max_depth_(max_depth), share_(share_percent), with_linespace_(with_linespace),
          max_leaf_prims_(max_leaf_prims) {}

    /// The registry's canonical form (harness/registry.cpp): every key, in declaration order.
    std::string spec() const override {
        const std::string nd = ":N=" + std::to_string(n_) + ",d=" + std::to_string(max_depth_);
        if (!with_linespace_) return "ntree" + nd;
        // The registry's canonical form: share only when it is not the paper's structure.
        return "linespace" + nd + (share_ ? ",share=" + std::to_string(share_) : std::string());
    }

    void build(const Scene& scene, const BuildOptions& options) override {
        scene_ = &scene;
        tree_ = {};
        line_spaces_ = {};
        NTreeBuildConfig config;
        config.n = n_;
        config.max_depth = max_depth_;
        config.max_leaf_prims = max_leaf_prims_;
        const std::uint64_t budget = options.memory_budget_bytes;
        config.check_budget = with_linespace_ ? line_space_budget_check(spec(), n_, share_, budget)
                                              : ntree_budget(spec(), budget);
        tree_ = build_ntree(scene, config);
        if (with_linespace_ && !tree_.empty()) {
            if (share_ != 0) check_share_budget(tree_, share_, spec(), budget);
            const MaskAtlas atlas(n_);  // set-up data only (section 3.3): the lookups never read it
            line_spaces_ = build_line_spaces(tree_, atlas, share_);
        }
    }

    void intersect(std::span<const Ray> rays, std::span<Hit> hits, TraceCounters* counters) const override {
        ntree_intersect(view(), rays, hits, counters);
    }

    void occluded(std::span<const Ray> rays, std::span<std::uint8_t> occluded, TraceCounters* counters) const override {
        ntree_occluded(view(), rays, occluded, counters);
    }

    MemoryReport memory() const override {
        MemoryReport report;
        report.parts.emplace_back("nodes", tree_.node_bytes());
        report.parts.emplace_back("primitive ids", tree_.prim_id_bytes());
        report.parts.emplace_back("leaf blocks", tree_.leaf_blocks.bytes());
        if (with_linespace_) {
            report.parts.emplace_back("line-space bits", line_spaces_.bytes());
            report.parts.emplace_back("line-space index", line_spaces_.index_bytes());
        }
        return report;
    }

    CounterSupport counter_support() const override { return {true, true, with_linespace_}; }

private:
    NTreeView view() const {
        const bool looked_up = with_linespace_ && line_spaces_.stored() > 0;  // none stored: the plain walk
        return {&tree_, scene_, looked_up ? &line_spaces_ : nullptr};
    }

    int n_, max_depth_, share_;
    bool with_linespace_;
    std::uint32_t max_leaf_prims_;
    const Scene* scene_ = nullptr;
    NTree tree_;
    LineSpaces line_spaces_;
};

}  // namespace

std::unique_ptr<Accel> make_ntree_accel(int n, int max_depth, bool with_linespace, std::uint32_t max_leaf_prims,
                                        int share_percent) {
    if (n < kNTreeMinN || n > kNTreeMaxN || max_depth < kNTreeMinDepth || max_depth > kNTreeMaxDepth ||
        share_percent < 0 || share_percent > kMaxLineSpaceShare || (!with_linespace && share_percent != 0))
        throw std::invalid_argument("make_ntree_accel: a parameter outside the registry's ranges");
    return std::make_unique<NTreeAccel>(n, max_depth, with_linespace, max_leaf_prims, share_percent);
}

}  // namespace lsb
