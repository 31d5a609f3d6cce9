// `ntree` and `linespace`: the Accel wrapper around the N-tree builder, the mask atlas, the
// line-space set-up and the traversal kernel.
#include "linespace/linespace_accel.h"

#include <cstdlib>
#include <string_view>

#include "harness/core/error.h"
#include "linespace/linespace_builder.h"
#include "linespace/mask_atlas.h"
#include "linespace/ntree_builder.h"
#include "linespace/ntree_traversal.h"

namespace lsb {
namespace {

/// Deliberate breakage for the CI gate's own tests (tests/test_ci_gate.cpp), chosen by the
/// environment at build time so the traversal is untouched: `linespace-full` marks every
/// shaft non-empty (exact, but no skips: the counters regress), `linespace-inverted` flips
/// every bit (wrong skips: mismatches against Embree).
void inject_fault(LineSpaces& ls) {
    const char* fault = std::getenv("LSB_FAULT_INJECTION");
    if (!fault) return;
    const std::string_view f(fault);
    if (f == "linespace-full")
        for (auto& w : ls.bits) w = ~std::uint64_t(0);
    else if (f == "linespace-inverted")
        for (auto& w : ls.bits) w = ~w;
}

class NTreeAccel final : public Accel {
public:
    NTreeAccel(int n, int max_depth, bool with_linespace, std::uint32_t max_leaf_prims)
        : n_(n), max_depth_(max_depth), with_linespace_(with_linespace), max_leaf_prims_(max_leaf_prims) {}

    std::string spec() const override {
        return std::string(with_linespace_ ? "linespace" : "ntree") + ":N=" + std::to_string(n_) +
               ",d=" + std::to_string(max_depth_);
    }

    void build(const Scene& scene, const BuildOptions& options) override {
        scene_ = &scene;
        tree_ = {};
        atlas_ = {};
        line_spaces_ = {};
        NTreeBuildConfig config;
        config.n = n_;
        config.max_depth = max_depth_;
        config.max_leaf_prims = max_leaf_prims_;
        config.memory_budget_bytes = options.memory_budget_bytes;
        config.spec = spec();
        if (with_linespace_) {
            // Charged before anything is allocated: the atlas and one line space per inner node.
            config.reserved_bytes = MaskAtlas::bytes_for(n_);
            config.reserved_what = "mask atlas";
            config.extra_bytes_per_inner = line_space_bytes(n_);
        }
        tree_ = build_ntree(scene, config);
        if (with_linespace_ && !tree_.empty()) {
            atlas_ = MaskAtlas(n_);
            line_spaces_ = build_line_spaces(tree_, atlas_);
            inject_fault(line_spaces_);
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
        if (with_linespace_) {
            report.parts.emplace_back("line-space bits", line_spaces_.bytes());
            report.parts.emplace_back("mask atlas", atlas_.bytes());
        }
        return report;
    }

    CounterSupport counter_support() const override { return {true, true, with_linespace_}; }

private:
    NTreeView view() const { return {&tree_, scene_, with_linespace_ && !tree_.empty() ? &line_spaces_ : nullptr}; }

    int n_, max_depth_;
    bool with_linespace_;
    std::uint32_t max_leaf_prims_;
    const Scene* scene_ = nullptr;
    NTree tree_;
    MaskAtlas atlas_;
    LineSpaces line_spaces_;
};

}  // namespace

std::unique_ptr<Accel> make_ntree_accel(int n, int max_depth, bool with_linespace, std::uint32_t max_leaf_prims) {
    const char* name = with_linespace ? "linespace" : "ntree";
    if (n < kNTreeMinN || n > kNTreeMaxN)
        throw InputError(std::string("structure '") + name + "': N=" + std::to_string(n) + " is out of range (2..16)");
    if (max_depth < kNTreeMinDepth || max_depth > kNTreeMaxDepth)
        throw InputError(std::string("structure '") + name + "': d=" + std::to_string(max_depth) +
                         " is out of range (1..8)");
    return std::make_unique<NTreeAccel>(n, max_depth, with_linespace, max_leaf_prims);
}

}  // namespace lsb
