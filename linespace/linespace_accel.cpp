// `ntree` and `linespace`: the Accel wrapper around the N-tree builder, the line-space set-up
// (per-node line spaces or the shared shaft table) and the traversal kernel.
#include "linespace/linespace_accel.h"

#include <stdexcept>

#include "core/budget.h"
#include "core/error.h"
#include "linespace/cell_expansion.h"
#include "linespace/linespace_builder.h"
#include "linespace/mask_atlas.h"
#include "linespace/ntree_auto.h"
#include "linespace/ntree_builder.h"
#include "linespace/ntree_packet.h"
#include "linespace/ntree_traversal.h"
#include "linespace/ntree_update.h"
#include "linespace/shaft_table.h"

namespace lsb {
namespace {

class NTreeAccel final : public Accel {
public:
    explicit NTreeAccel(const NTreeAccelConfig& config) : config_(config) {}

    /// The name it was made under (NTreeAccelConfig::spec): the registry's canonical form.
    std::string spec() const override {
        if (!config_.spec.empty()) return config_.spec;
        return config_.with_linespace ? "linespace" : "ntree";
    }

    void build(const Scene& scene, const BuildOptions& options) override {
        scene_ = &scene;
        tree_ = {};
        line_spaces_ = {};
        table_ = {};
        expansion_ = {};
        const NTreeAccelConfig& c = config_;
        const bool paper = c.with_linespace && c.mode == LineSpaceMode::kPaper;
        const bool table = c.with_linespace && c.mode == LineSpaceMode::kTable;
        NTreeBuildConfig config;
        config.n = c.n;
        config.max_depth = c.max_depth;
        config.max_leaf_prims = c.max_leaf_prims;
        config.dense = c.dense || c.counting;  // in-place updates address every cell
        config.room = options.room;
        const std::uint64_t budget = options.memory_budget_bytes;
        config.check_budget = paper ? line_space_budget_check(spec(), c.n, c.share_percent, budget)
                                    : ntree_budget(spec(), budget);
        auto_ = {};
        if (c.auto_params) {  // the choice is part of the build, and of its time
            auto_ = choose_ntree_n(scene, config);
            config.n = auto_.n;
            config.by_cost = true;
            if (paper) config.check_budget = line_space_budget_check(spec(), config.n, c.share_percent, budget);
        }
        tree_ = build_ntree(scene, config);
        if (tree_.empty()) return;
        if (paper) {
            if (c.share_percent != 0) check_share_budget(tree_, c.share_percent, spec(), budget);
            MaskAtlas atlas(tree_.n);  // set-up data only (section 3.3): the lookups never read it
            line_spaces_ = build_line_spaces(tree_, atlas, c.share_percent);
            if (c.counting) {  // the updates need the atlas again: kept
                counts_ = LineSpaceCounts(tree_, atlas);
                atlas_ = std::move(atlas);
            }
        } else if (table) {
            const int m = c.table_resolution ? c.table_resolution : shaft_table_resolution(tree_.n, tree_.bytes());
            const std::uint64_t needed = tree_.bytes() + shaft_table_bytes(tree_.n, m);
            if (budget != 0 && needed > budget)
                throw over_budget(spec(), needed,
                                  "tree " + format_bytes(tree_.bytes()) + ", shaft table at M=" + std::to_string(m) + " " +
                                      format_bytes(shaft_table_bytes(tree_.n, m)),
                                  budget);
            table_ = build_shaft_table(tree_, m);
        }
        if (c.expand) build_expansion(budget);
    }

    void intersect(std::span<const Ray> rays, std::span<Hit> hits, TraceCounters* counters) const override {
        if (approximate()) throw std::logic_error(spec() + " answers any-hit queries only");
        if (config_.packet) ntree_packet_intersect(view(), rays, hits, counters, config_.packet_lookup, config_.packet);
        else ntree_intersect(view(), rays, hits, counters);
    }

    void occluded(std::span<const Ray> rays, std::span<std::uint8_t> occluded, TraceCounters* counters) const override {
        if (config_.packet) ntree_packet_occluded(view(), rays, occluded, counters, config_.packet_lookup, config_.packet);
        else ntree_occluded(view(), rays, occluded, counters);
    }

    MemoryReport memory() const override {
        MemoryReport report;
        report.parts.emplace_back("nodes", tree_.node_bytes());
        report.parts.emplace_back("primitive ids", tree_.prim_id_bytes());
        report.parts.emplace_back("leaf blocks", tree_.leaf_blocks.bytes());
        if (config_.with_linespace && config_.mode == LineSpaceMode::kPaper) {
            report.parts.emplace_back("line-space bits", line_spaces_.bytes());
            report.parts.emplace_back("line-space index", line_spaces_.index_bytes());
            if (config_.counting) {
                report.parts.emplace_back("line-space counters", counts_.bytes());
                report.parts.emplace_back("mask atlas (kept for updates)", atlas_.bytes());
            }
        } else if (config_.with_linespace) {
            report.parts.emplace_back("shaft table (M=" + std::to_string(table_.m) + ")", table_.bytes());
        }
        if (config_.expand) report.parts.emplace_back("cell expansion", expansion_.bytes());
        return report;
    }

    CounterSupport counter_support() const override {
        if (config_.packet) return {true, true, config_.with_linespace, false, false, false, true};  // parts are per ray
        return {true, true, config_.with_linespace, true, true, config_.expand};
    }
    bool approximate() const override { return config_.approx_depth > 0; }

    bool updatable() const override {
        return !config_.expand && !config_.auto_params &&
               (config_.counting || (!config_.with_linespace && config_.dense));
    }
    void remove(std::span<const std::uint32_t> prims) override {
        TreeUpdate u = update_target();
        remove_primitives(u, prims);
    }
    void insert(std::span<const std::uint32_t> prims) override {
        TreeUpdate u = update_target();
        insert_primitives(u, prims);
    }

    std::vector<std::pair<std::string, std::uint64_t>> shape() const override {
        std::uint64_t leaves = 0, refs = 0, max_depth = 0;
        for (const NTreeChild& c : tree_.children)
            if (c.count != 0 && c.count != kInnerChild) ++leaves, refs += c.count;
        for (const NTreeNode& n : tree_.nodes) max_depth = std::max<std::uint64_t>(max_depth, n.depth + 1);
        std::vector<std::pair<std::string, std::uint64_t>> s = {
            {"inner nodes", tree_.nodes.size()}, {"leaves", leaves}, {"primitive references", refs},
            {"child records", tree_.children.size()}, {"levels of inner nodes", max_depth}};
        if (line_spaces_.stored() > 0) s.emplace_back("line spaces", line_spaces_.stored());
        if (table_.m > 0) s.emplace_back("shaft table patches per face side", std::uint64_t(table_.m));
        return s;
    }
    /// mode=table: the patches per face side of its shaft table (M=0 picks them from the tree);
    /// auto=1: the N chosen and the candidates' modelled costs.
    std::string settings() const override {
        std::string s;
        const auto add = [&](const std::string& item) { s += (s.empty() ? "" : ",") + item; };
        if (table_.m > 0) add("M=" + std::to_string(table_.m));
        if (config_.auto_params && auto_.n > 0) add(auto_.settings());
        if (config_.packet) add(ntree_packet_settings(config_.packet));
        return s;
    }

private:
    NTreeView view() const {
        NTreeView v{&tree_, scene_, nullptr, nullptr, nullptr, 0};
        if (line_spaces_.stored() > 0) v.line_spaces = &line_spaces_;  // none stored: the plain walk
        if (v.line_spaces) v.approx_depth = config_.approx_depth;
        if (table_.m > 0) v.table = &table_;
        if (config_.expand && !tree_.empty()) v.expansion = &expansion_;
        return v;
    }

    /// The expansion's boxes, charged to the budget beside everything built before them.
    void build_expansion(std::uint64_t budget) {
        if (tree_.empty()) return;
        const std::uint64_t before = memory().total() - expansion_.bytes();
        const std::uint64_t needed = cell_expansion_bytes(tree_.n, tree_.nodes.size());
        if (budget != 0 && before + needed > budget)
            throw over_budget(spec(), before + needed,
                              "the rest " + format_bytes(before) + ", cell expansion " + format_bytes(needed), budget);
        expansion_ = build_cell_expansion(tree_);
    }

    TreeUpdate update_target() {
        if (!updatable()) throw std::logic_error(spec() + " does not update");
        TreeUpdate u{tree_, *scene_};
        if (config_.counting) u.spaces = &line_spaces_, u.counts = &counts_, u.atlas = &atlas_;
        u.pending = &pending_merges_;
        return u;
    }

    NTreeAccelConfig config_;
    const Scene* scene_ = nullptr;
    LineSpaceCounts counts_;
    MaskAtlas atlas_;
    NTree tree_;
    LineSpaces line_spaces_;
    ShaftTable table_;
    CellExpansion expansion_;
    PendingMerges pending_merges_;  ///< from a remove() to the insert() after it
    NTreeAutoChoice auto_;          ///< auto=1: what the cost model chose
};

}  // namespace

std::unique_ptr<Accel> make_ntree_accel(const NTreeAccelConfig& c) {
    if (c.n < kNTreeMinN || c.n > kNTreeMaxN || c.max_depth < kNTreeMinDepth || c.max_depth > kNTreeMaxDepth ||
        c.max_leaf_prims < 1 || c.max_leaf_prims > std::uint32_t(kMaxNTreeLeaf) || c.share_percent < 0 ||
        c.share_percent > kMaxLineSpaceShare || c.table_resolution < 0 || c.table_resolution > kNTreeMaxN ||
        c.approx_depth < 0 || c.approx_depth > kNTreeMaxDepth)
        throw std::invalid_argument("make_ntree_accel: a parameter outside the registry's ranges");
    const std::string name = c.with_linespace ? "linespace" : "ntree";
    if (c.share_percent != 0 && !(c.with_linespace && c.mode == LineSpaceMode::kPaper))
        throw InputError("structure '" + name + "': share=" + std::to_string(c.share_percent) + " goes with mode=paper");
    if (c.table_resolution != 0 && !(c.with_linespace && c.mode == LineSpaceMode::kTable))
        throw InputError("structure '" + name + "': M=" + std::to_string(c.table_resolution) + " goes with mode=table");
    if (c.table_resolution > c.n)
        throw InputError("structure '" + name + "': M=" + std::to_string(c.table_resolution) +
                         " is above N=" + std::to_string(c.n) + " (patches per face side: 2..N)");
    if (c.counting && !(c.with_linespace && c.mode == LineSpaceMode::kPaper && c.share_percent == 0))
        throw InputError("structure '" + name + "': count=1 goes with mode=paper and share=0 (a line space per inner node)");
    if (c.counting && c.expand)
        throw InputError("structure '" + name + "': count=1 and expand=1 do not go together (the boxes are not updated)");
    if (c.counting && c.approx_depth != 0)
        throw InputError("structure '" + name + "': count=1 and approx do not go together");
    if (c.approx_depth != 0 && !(c.with_linespace && c.mode == LineSpaceMode::kPaper))
        throw InputError("structure '" + name + "': approx=" + std::to_string(c.approx_depth) + " goes with mode=paper");
    if (c.approx_depth > c.max_depth)
        throw InputError("structure '" + name + "': approx=" + std::to_string(c.approx_depth) + " is deeper than d=" +
                         std::to_string(c.max_depth) + " (approx: the depth from which line spaces decide, 1..d)");
    if (c.auto_params && c.max_leaf_prims != kDefaultMaxLeafPrims)
        throw InputError("structure '" + name + "': leaf=" + std::to_string(c.max_leaf_prims) +
                         " does not go with auto=1 (the cost model chooses where to stop splitting)");
    if (c.auto_params && (c.table_resolution != 0 || c.counting))
        throw InputError("structure '" + name + "': auto=1 goes with M=0 and count=0 (N is chosen at build time)");
    if (c.packet != 0 && c.packet != kNTreePacketWidth && c.packet != kNTreeTileWidth)
        throw InputError("structure '" + name + "': packet=" + std::to_string(c.packet) + " is not a packet width (0, " +
                         std::to_string(kNTreePacketWidth) + " or " + std::to_string(kNTreeTileWidth) + ")");
    if (c.packet != 0 && (c.expand || c.approx_depth != 0 || (c.with_linespace && c.mode == LineSpaceMode::kTable)))
        throw InputError("structure '" + name + "': packet=" + std::to_string(c.packet) +
                         " goes with the plain N-tree and the paper's line space (not expand, approx or mode=table)");
    if (c.packet_lookup != PacketLookup::kRay && (c.packet == 0 || !c.with_linespace))
        throw InputError("structure '" + name + "': lookup=" + kPacketLookupNames[int(c.packet_lookup)] +
                         " goes with packet=" + std::to_string(kNTreePacketWidth) + " or " +
                         std::to_string(kNTreeTileWidth) + " (how a packet asks the line space)");
    if (c.packet_lookup == PacketLookup::kTile && c.packet != kNTreeTileWidth)
        throw InputError("structure '" + name + "': lookup=tile goes with packet=" + std::to_string(kNTreeTileWidth) +
                         " (one test for a tile's frustum)");
    if (c.table_resolution == 1)
        throw InputError("structure '" + name + "': M=1 gives one patch per face: use M=2..N or 0 (automatic)");
    return std::make_unique<NTreeAccel>(c);
}

std::unique_ptr<Accel> make_ntree_accel(int n, int max_depth, bool with_linespace, std::uint32_t max_leaf_prims,
                                        int share_percent) {
    NTreeAccelConfig c;
    c.n = n;
    c.max_depth = max_depth;
    c.max_leaf_prims = max_leaf_prims;
    c.with_linespace = with_linespace;
    c.share_percent = share_percent;
    if (!with_linespace && share_percent != 0) throw std::invalid_argument("make_ntree_accel: share without a line space");
    // The canonical form of these four keys: leaf and share only away from their defaults.
    c.spec = std::string(with_linespace ? "linespace" : "ntree") + ":N=" + std::to_string(n) + ",d=" +
             std::to_string(max_depth) +
             (max_leaf_prims != kDefaultMaxLeafPrims ? ",leaf=" + std::to_string(max_leaf_prims) : "") +
             (share_percent != 0 ? ",share=" + std::to_string(share_percent) : "");
    return make_ntree_accel(c);
}

}  // namespace lsb
