// lsbench_faulty: lsbench whose `linespace` corrupts its line spaces on purpose, so that the
// tests can show that a broken traversal is caught: scripts/lsb gate fails (test_ci_gate.cpp),
// verify and sweep exit 1 (test_cli.cpp). A test program only; the shipped lsbench has no
// fault code and reads no such setting.
//
// LSB_FAULTY_LINESPACE chooses the fault, applied to the stored bits once they are built:
//   full       every shaft marked non-empty: still exact, but nothing is skipped, so the cost
//              counters regress;
//   inverted   every bit flipped: empty shafts look occupied and occupied ones empty, so rays
//              skip nodes they hit (mismatches against Embree);
//   unset, ""  no fault: the line space exactly as lsbench builds it.
// The structure is built through linespace's public functions as linespace_accel.cpp does,
// with the same spec(), memory() and counter_support(), so that its result rows carry the
// same keys and columns as the real structure's (the CI baseline's).
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>
#include <string>

#include "core/accel.h"
#include "core/error.h"
#include "harness/cli.h"
#include "harness/registry.h"
#include "linespace/linespace_accel.h"
#include "linespace/linespace_builder.h"
#include "linespace/mask_atlas.h"
#include "linespace/ntree_builder.h"
#include "linespace/ntree_traversal.h"

namespace lsb {
namespace {

enum class Fault { none, full, inverted };

std::optional<Fault> parse_fault(const char* text) {
    const std::string f = text ? text : "";
    if (f.empty()) return Fault::none;
    if (f == "full") return Fault::full;
    if (f == "inverted") return Fault::inverted;
    return std::nullopt;
}

void corrupt(LineSpaces& ls, Fault fault) {
    if (fault == Fault::full)
        for (auto& w : ls.bits) w = ~std::uint64_t(0);
    else if (fault == Fault::inverted)
        for (auto& w : ls.bits) w = ~w;
}

/// `linespace:N=n,d=d,leaf=L,share=p` (the paper's mode) with the chosen fault in its bits.
class FaultyLineSpace final : public Accel {
public:
    FaultyLineSpace(const std::map<std::string, int>& params, Fault fault)
        : spec_(AccelSpec{"linespace", params}.canonical()), n_(params.at("N")), max_depth_(params.at("d")),
          leaf_(std::uint32_t(params.at("leaf"))), dense_(params.at("dense") != 0), share_(params.at("share")),
          fault_(fault) {
        if (params.at("mode") != int(LineSpaceMode::kPaper)) throw InputError("lsbench_faulty breaks mode=paper only");
    }

    std::string spec() const override { return spec_; }

    void build(const Scene& scene, const BuildOptions& options) override {
        scene_ = &scene;
        tree_ = {};
        line_spaces_ = {};
        NTreeBuildConfig config;
        config.n = n_;
        config.max_depth = max_depth_;
        config.max_leaf_prims = leaf_;
        config.dense = dense_;
        config.check_budget = line_space_budget_check(spec_, n_, share_, options.memory_budget_bytes);
        tree_ = build_ntree(scene, config);
        if (tree_.empty()) return;
        if (share_ != 0) check_share_budget(tree_, share_, spec_, options.memory_budget_bytes);
        const MaskAtlas atlas(n_);
        line_spaces_ = build_line_spaces(tree_, atlas, share_);
        corrupt(line_spaces_, fault_);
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
        report.parts.emplace_back("line-space bits", line_spaces_.bytes());
        report.parts.emplace_back("line-space index", line_spaces_.index_bytes());
        return report;
    }

    CounterSupport counter_support() const override { return {true, true, true}; }

private:
    NTreeView view() const { return {&tree_, scene_, line_spaces_.stored() > 0 ? &line_spaces_ : nullptr}; }

    std::string spec_;
    int n_, max_depth_;
    std::uint32_t leaf_;
    bool dense_;
    int share_;
    Fault fault_;
    const Scene* scene_ = nullptr;
    NTree tree_;
    LineSpaces line_spaces_;
};

}  // namespace
}  // namespace lsb

int main(int argc, char** argv) {
    const char* setting = std::getenv("LSB_FAULTY_LINESPACE");
    const std::optional<lsb::Fault> fault = lsb::parse_fault(setting);
    if (!fault) {
        std::fprintf(stderr, "lsbench_faulty: error: LSB_FAULTY_LINESPACE='%s' (accepted: full, inverted, or unset)\n",
                     setting);
        return 2;
    }
    lsb::replace_structure_factory("linespace", [f = *fault](const std::map<std::string, int>& params) {
        return std::make_unique<lsb::FaultyLineSpace>(params, f);
    });
    return lsb::lsbench_main(argc, argv);
}
