#include "linespace/ntree_builder.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <span>
#include <utility>

#include "core/budget.h"
#include "core/error.h"
#include "core/overlap.h"

namespace lsb {
namespace {

/// A primitive slot of a leaf: its id and its share of the leaf block (core/leaf_blocks.h).
constexpr std::uint64_t kBytesPerSlot = sizeof(std::uint32_t) + sizeof(PrimBlock) / kBlockLanes;

/// Primitives per parallel binning task of one node.
constexpr std::size_t kBinChunk = 4096;

/// A node of the level being built, with the primitives binned into it.
struct PendingNode {
    std::uint32_t node = 0;
    std::vector<std::uint32_t> prims;
};

/// The boxes the exact tests see, enlarged(child_box(node, n, x, y, z), margin), coordinate
/// by coordinate: child x's bounds along an axis are lo[axis][x] and hi[axis][x].
struct ChildPlanes {
    float lo[3][kNTreeMaxN], hi[3][kNTreeMaxN];

    ChildPlanes(const NTreeNode& node, int n, float margin) {
        for (int a = 0; a < 3; ++a)
            for (int k = 0; k < n; ++k) {
                lo[a][k] = split_coordinate(node.lo[a], node.hi[a], k, n) - margin;
                hi[a][k] = split_coordinate(node.lo[a], node.hi[a], k + 1, n) + margin;
            }
    }
    Aabb box(int x, int y, int z) const { return {{lo[0][x], lo[1][y], lo[2][z]}, {hi[0][x], hi[1][y], hi[2][z]}}; }
};

/// Child index range along `axis` that can overlap [lo, hi] enlarged by the margin; one more
/// margin of slack absorbs the rounding of the index computation (the exact test decides).
void candidate_range(const NTreeNode& node, int n, int axis, float lo, float hi, float margin, int& i0, int& i1) {
    auto index = [&](float x) {
        const float f = (x - node.lo[axis]) * node.inv_cell[axis];
        return int(std::clamp(f, 0.0f, float(n - 1)));
    };
    i0 = index(lo - 2.0f * margin);
    i1 = index(hi + 2.0f * margin);
}

/// Calls emit(cell) for every child whose enlarged box the primitive overlaps, in cell order:
/// a triangle set up once and tested a row of candidate cells at a time.
template <class Emit>
void for_each_overlapped_child(const Scene& scene, const NTreeNode& node, int n, float margin,
                               const ChildPlanes& planes, std::uint32_t prim, Emit&& emit) {
    const Aabb b = scene.prim_bounds(prim);
    int lo[3], hi[3];
    for (int a = 0; a < 3; ++a) candidate_range(node, n, a, b.lo[a], b.hi[a], margin, lo[a], hi[a]);
    if (scene.is_sphere(prim)) {
        const Sphere& s = scene.sphere(prim);
        for (int z = lo[2]; z <= hi[2]; ++z)
            for (int y = lo[1]; y <= hi[1]; ++y)
                for (int x = lo[0]; x <= hi[0]; ++x)
                    if (sphere_overlaps_box(s, planes.box(x, y, z))) emit(cell_index(n, x, y, z));
        return;
    }
    if (lo[0] == hi[0] && lo[1] == hi[1] && lo[2] == hi[2]) {
        // One candidate: a triangle inside its box overlaps it, the common case deep down.
        const Aabb box = planes.box(lo[0], lo[1], lo[2]);
        if (box.contains(b.lo) && box.contains(b.hi)) {
            emit(cell_index(n, lo[0], lo[1], lo[2]));
            return;
        }
    }
    const TriangleBoxTester tester(scene.triangles[prim]);
    TriangleBoxTester::Row row;
    for (int z = lo[2]; z <= hi[2]; ++z)
        for (int y = lo[1]; y <= hi[1]; ++y) {
            if (!tester.begin_row(planes.lo[1][y], planes.hi[1][y], planes.lo[2][z], planes.hi[2][z],
                                  planes.lo[0][lo[0]], planes.hi[0][hi[0]], row))
                continue;
            // The cells of a row that overlap are consecutive (every axis's test is monotone in
            // x, rounding included): stop at the first miss after a hit.
            bool hit = false;
            for (int x = lo[0]; x <= hi[0]; ++x) {
                if (tester.overlaps_in_row(row, planes.lo[0][x], planes.hi[0][x])) {
                    emit(cell_index(n, x, y, z));
                    hit = true;
                } else if (hit) {
                    break;
                }
            }
        }
}

/// A primitive binned into a child cell, before the counting sort by cell.
struct CellPrim {
    std::uint32_t cell, prim;
};

/// Bins the primitives in their order, appending (cell, prim) pairs to `out`.
void bin_range(const Scene& scene, const NTreeNode& node, int n, float margin, const ChildPlanes& planes,
               std::span<const std::uint32_t> prims, std::vector<CellPrim>& out) {
    for (const std::uint32_t prim : prims)
        for_each_overlapped_child(scene, node, n, margin, planes, prim,
                                  [&](std::uint32_t cell) { out.push_back({cell, prim}); });
}

/// Counting sort of the pairs by cell, stable. The per-cell counts live in a buffer the
/// thread reuses (nothing here waits on TBB, so no other task of the thread can take it).
ChildBins sort_by_cell(std::span<const std::vector<CellPrim>> pairs, std::uint32_t cells) {
    thread_local std::vector<std::uint32_t> cursor;
    cursor.assign(cells, 0);
    std::size_t total = 0;
    for (const auto& chunk : pairs) {
        total += chunk.size();
        for (const CellPrim& cp : chunk) ++cursor[cp.cell];
    }
    ChildBins bins;
    bins.prims.resize(total);
    std::uint32_t begin = 0;
    for (std::uint32_t c = 0; c < cells; ++c) {
        if (cursor[c] == 0) continue;
        bins.cells.push_back(c);
        bins.offsets.push_back(begin);
        begin += std::exchange(cursor[c], begin);
    }
    bins.offsets.push_back(begin);
    for (const auto& chunk : pairs)
        for (const CellPrim& cp : chunk) bins.prims[cursor[cp.cell]++] = cp.prim;
    return bins;
}

/// Charges the tree's growth to the budget check: refs_only(...) is the cheap test of the
/// parallel binning loop (does the check refuse already?), check(...) the real one.
struct BudgetLedger {
    const NTreeBuildConfig& config;

    NTreeSize size(std::uint64_t inner_nodes, std::uint64_t slots, std::uint64_t prim_refs) const {
        return {config.n, inner_nodes, slots, prim_refs};
    }
    void check(std::uint64_t inner_nodes, std::uint64_t slots, std::uint64_t prim_refs) const {
        if (config.check_budget) config.check_budget(size(inner_nodes, slots, prim_refs));
    }
    bool refuses(std::uint64_t inner_nodes, std::uint64_t slots, std::uint64_t prim_refs) const {
        try {
            check(inner_nodes, slots, prim_refs);
            return false;
        } catch (const InputError&) {
            return true;
        }
    }
};

}  // namespace

/// Parallel over chunks of primitives.
ChildBins bin_into_children(const Scene& scene, const NTreeNode& node, int n, float margin,
                            std::span<const std::uint32_t> prims) {
    const ChildPlanes planes(node, n, margin);
    const std::uint32_t cells = std::uint32_t(n) * n * n;
    if (prims.size() <= kBinChunk) {
        // Most nodes: one chunk, binned into a buffer the thread reuses (no TBB wait while
        // it is in use, so no other task of this thread can take it meanwhile).
        thread_local std::vector<CellPrim> scratch;
        scratch.clear();
        bin_range(scene, node, n, margin, planes, prims, scratch);
        return sort_by_cell({&scratch, 1}, cells);
    }
    const std::size_t chunks = (prims.size() + kBinChunk - 1) / kBinChunk;
    std::vector<std::vector<CellPrim>> pairs(chunks);
    tbb::parallel_for(std::size_t(0), chunks, [&](std::size_t c) {
        const std::size_t begin = c * kBinChunk, count = std::min(prims.size() - begin, kBinChunk);
        pairs[c].reserve(2 * count);
        bin_range(scene, node, n, margin, planes, prims.subspan(begin, count), pairs[c]);
    });
    return sort_by_cell(pairs, cells);
}

std::uint64_t NTreeSize::bytes() const {
    return inner_nodes * ntree_inner_node_bytes(n) + child_slots * sizeof(NTreeChild) + prim_ids * kBytesPerSlot;
}

std::string NTreeSize::parts() const {
    return std::to_string(inner_nodes) + " inner nodes " + format_bytes(inner_nodes * ntree_inner_node_bytes(n)) +
           ", " + std::to_string(child_slots) + " child slots " + format_bytes(child_slots * sizeof(NTreeChild)) + ", " +
           std::to_string(prim_ids) + " primitive slots with their leaf blocks " + format_bytes(prim_ids * kBytesPerSlot);
}

NTreeBudgetCheck ntree_budget(const std::string& structure, std::uint64_t budget) {
    if (budget == 0) return {};
    return [structure, budget](const NTreeSize& size) {
        if (size.bytes() > budget) throw over_budget(structure, size.bytes(), size.parts(), budget);
    };
}

std::uint64_t ntree_inner_node_bytes(int n) {
    const std::uint64_t cells = std::uint64_t(n) * n * n;
    return sizeof(NTreeNode) + (cells + 63) / 64 * sizeof(OccupancyWord);
}

Aabb ntree_root_box(const Aabb& bounds) {
    const float margin = binning_margin(bounds);
    const Vec3 ext = bounds.extent();
    const float floor = std::max(max_component(ext) / 16.0f, 8.0f * margin);
    Aabb box = bounds;
    for (int a = 0; a < 3; ++a) {
        if (ext[a] >= floor) continue;
        const float c = 0.5f * (bounds.lo[a] + bounds.hi[a]);
        box.lo[a] = std::min(bounds.lo[a], c - 0.5f * floor);
        box.hi[a] = std::max(bounds.hi[a], c + 0.5f * floor);
    }
    return enlarged(box, margin);
}

namespace {

/// The root's primitives: all but the degenerate triangles, which no ray ever hits; of those
/// every `stride`-th (a sample).
PendingNode root_pending(const Scene& scene, std::uint32_t stride) {
    PendingNode root;
    std::uint32_t seen = 0;
    for (std::uint32_t p = 0; p < scene.prim_count(); ++p)
        if ((p >= scene.triangle_count() || !scene.degenerate[p]) && seen++ % stride == 0) root.prims.push_back(p);
    return root;
}

/// Bins every node of the level into its children (in parallel); stops early, and refuses,
/// once the references alone exceed the budget. Every pending reference ends in at least one
/// slot, and a node's binned references replace its pending ones: the level's growth is what
/// binning adds beyond them. Reserves room for the level's slots and references at once.
std::vector<ChildBins> bin_level(const Scene& scene, NTree& tree, const NTreeBuildConfig& config,
                                 const BudgetLedger& ledger, const std::vector<PendingNode>& level) {
    std::uint64_t pending_refs = 0;
    for (const PendingNode& p : level) pending_refs += p.prims.size();
    const std::uint64_t refs_so_far = tree.prim_ids.size() + pending_refs;
    std::vector<ChildBins> bins(level.size());
    std::atomic<std::uint64_t> binned_refs{0}, growth{0};
    std::atomic<bool> over{false};
    tbb::parallel_for(std::size_t(0), level.size(), [&](std::size_t i) {
        if (over.load(std::memory_order_relaxed)) return;
        bins[i] = bin_into_children(scene, tree.nodes[level[i].node], config.n, tree.margin, level[i].prims);
        const std::uint64_t binned = bins[i].prims.size(), pending = level[i].prims.size();
        binned_refs += binned;
        const std::uint64_t grown = growth += binned > pending ? binned - pending : 0;
        if (ledger.refuses(tree.nodes.size(), tree.children.size(), refs_so_far + grown)) over = true;
    });
    if (over) ledger.check(tree.nodes.size(), tree.children.size(), refs_so_far + growth);
    // Room for the level at once: its slots, and its references should all become leaves.
    std::size_t slots = 0;
    for (const ChildBins& b : bins) slots += config.dense ? tree.cells_per_node() : b.cells.size();
    tree.children.reserve(tree.children.size() + slots);
    tree.prim_ids.reserve(tree.prim_ids.size() + binned_refs);
    return bins;
}

/// How a node's primitives spread over its children: the fraction of its cells occupied and
/// the references binned per primitive. The cost model expects a child to spread alike.
struct Spread {
    double occupied = 1, refs_per_prim = 1;
};

/// The cost model's split rule (by_cost): the child's N^3 cells cost a ray less than the child
/// as a leaf. A line meets N cells of a node on average and each child with chance 1/N^2.
bool split_pays(const NTreeBuildConfig& config, std::uint32_t count, const Spread& spread) {
    const NTreeCosts& c = config.costs;
    const double n = config.n, prims = double(count) * config.sample_stride;
    const double as_leaf = c.leaf + c.prim * prims;
    const double as_node = c.walk + n * c.cell + spread.occupied * n * c.leaf + c.prim * prims * spread.refs_per_prim / (n * n);
    return as_node < as_leaf;
}

/// The child of `node` in `cell` with primitives `ids`: a node of the next level when it is
/// worth subdividing (depth, primitive count or the cost model, box wide enough for the
/// margin), else a leaf.
void add_child(NTree& tree, const NTreeBuildConfig& config, const NTreeNode& node, std::uint32_t cell,
               std::span<const std::uint32_t> ids, const Spread& spread, std::vector<PendingNode>& next) {
    const int n = config.n;
    const std::uint32_t count = std::uint32_t(ids.size());
    const Aabb box = child_box(node, n, int(cell % n), int(cell / n % n), int(cell / (n * n)));
    const bool worth = config.by_cost ? split_pays(config, count, spread) : count > config.max_leaf_prims;
    const bool split = int(node.depth) + 1 < config.max_depth && worth &&
                       min_component(box.extent()) / float(n) >= 2.0f * tree.margin;
    if (split) {
        tree.children.push_back({std::uint32_t(tree.nodes.size()), kInnerChild});
        tree.nodes.push_back(make_ntree_node(box, n, node.depth + 1));
        next.push_back({tree.children.back().first, {ids.begin(), ids.end()}});
    } else {
        const std::uint64_t first = append_leaf(tree.prim_ids, ids.data(), ids.data() + count);
        tree.children.push_back({std::uint32_t(first), count});
    }
}

/// Flattens one binned node: its non-empty children get consecutive slots in cell order (a
/// dense tree also gets a record for every empty cell), its occupancy bits and their ranks.
void flatten_node(NTree& tree, const NTreeBuildConfig& config, std::uint32_t parent, std::size_t prims,
                  const ChildBins& bins, std::vector<PendingNode>& next) {
    const Spread spread{double(bins.cells.size()) / tree.cells_per_node(),
                        prims ? double(bins.prims.size()) / double(prims) : 1.0};
    const NTreeNode node = tree.nodes[parent];  // a copy: nodes grows below
    const std::uint32_t first_child = std::uint32_t(tree.children.size());
    tree.nodes[parent].first_child = first_child;
    OccupancyWord* occ = tree.occupancy.data() + std::size_t(parent) * tree.occupancy_words;
    for (std::size_t k = 0; k < bins.cells.size(); ++k) {
        const std::uint32_t c = bins.cells[k];
        if (config.dense)  // a record for every empty cell before this one
            while (tree.children.size() < first_child + c) tree.children.push_back({0, 0});
        const std::uint32_t begin = bins.offsets[k], count = bins.offsets[k + 1] - begin;
        occ[c >> 6].bits |= std::uint64_t(1) << (c & 63u);
        add_child(tree, config, node, c, std::span<const std::uint32_t>(bins.prims).subspan(begin, count), spread,
                  next);
    }
    if (config.dense)
        while (tree.children.size() < first_child + tree.cells_per_node()) tree.children.push_back({0, 0});
    std::uint32_t rank = 0;  // occupied cells before each word
    for (std::uint32_t w = 0; w < tree.occupancy_words; ++w) {
        occ[w].rank = rank;
        rank += std::uint32_t(std::popcount(occ[w].bits));
    }
    if (tree.children.size() > 0xffffffffull || tree.prim_ids.size() > 0xffffffffull)
        throw InputError("N-tree: more child slots or primitive ids than 32-bit indices address");
}

/// The root node over the scene's bounds and the room its moving primitives need
/// (ntree_root_box), and the binning margin of those bounds.
void add_root(const Scene& scene, const NTreeBuildConfig& config, NTree& tree) {
    Aabb covered = scene.bounds;
    covered.extend(config.room);
    tree.margin = binning_margin(covered);
    tree.root_box = ntree_root_box(covered);
    tree.root_max_abs = max_component(max(abs(tree.root_box.lo), abs(tree.root_box.hi)));
    tree.nodes.push_back(make_ntree_node(tree.root_box, config.n, 0));
}

/// The leaf blocks over the finished primitive ids, and every array at its final size.
void finish_tree(const Scene& scene, NTree& tree) {
    pad_to_blocks(tree.prim_ids);
    tree.leaf_blocks = LeafBlocks(scene, tree.prim_ids);
    tree.nodes.shrink_to_fit();
    tree.children.shrink_to_fit();
    tree.occupancy.shrink_to_fit();
    tree.prim_ids.shrink_to_fit();
}

}  // namespace

NTree build_ntree(const Scene& scene, const NTreeBuildConfig& config) {
    NTree tree;
    tree.n = config.n;
    tree.dense = config.dense;
    tree.max_depth = config.max_depth;
    tree.max_leaf_prims = config.max_leaf_prims;
    tree.occupancy_words = (tree.cells_per_node() + 63) / 64;
    const BudgetLedger ledger{config};

    PendingNode root = root_pending(scene, std::max<std::uint32_t>(config.sample_stride, 1));
    // Even an empty tree is refused when the rest of the structure alone is over the budget.
    ledger.check(root.prims.empty() ? 0 : 1, 0, root.prims.size());
    if (root.prims.empty()) return tree;

    add_root(scene, config, tree);
    std::vector<PendingNode> level;
    level.push_back(std::move(root));

    // Level by level: bin the level's nodes, then flatten them; leaves append their ids,
    // subdivided children become nodes of the next level.
    while (!level.empty()) {
        tree.occupancy.resize(tree.nodes.size() * std::size_t(tree.occupancy_words));
        std::vector<ChildBins> bins = bin_level(scene, tree, config, ledger, level);
        std::vector<PendingNode> next;
        for (std::size_t i = 0; i < level.size(); ++i) {
            const std::size_t prims = level[i].prims.size();
            level[i].prims = {};
            flatten_node(tree, config, level[i].node, prims, bins[i], next);
            bins[i] = {};
        }
        level = std::move(next);
        std::uint64_t refs = tree.prim_ids.size();
        for (const PendingNode& p : level) refs += p.prims.size();
        ledger.check(tree.nodes.size(), tree.children.size(), refs);
    }
    finish_tree(scene, tree);
    return tree;
}

namespace {

double node_model_cost(const NTree& tree, std::uint32_t index, const NTreeCosts& costs, double count_scale,
                       double line) {
    const NTreeNode& node = tree.nodes[index];
    const OccupancyWord* occ = tree.occupancy_of(index);
    const double chance = 1.0 / (double(tree.n) * tree.n);  // S(child) / S(node)
    double cost = costs.walk + line + tree.n * costs.cell;
    for (std::uint32_t cell = 0; cell < tree.cells_per_node(); ++cell) {
        if (!NTree::is_occupied(occ, cell)) continue;
        const NTreeChild& child = tree.children[tree.slot_of(node, occ, cell)];
        cost += chance * (child.count == kInnerChild ? node_model_cost(tree, child.first, costs, count_scale, line)
                                                     : costs.leaf + line + costs.prim * child.count * count_scale);
    }
    return cost;
}

}  // namespace

double ntree_line_cost(const NTreeCosts& costs, double bytes) {
    const auto beyond = [&](double cache) { return bytes > cache ? 1.0 - cache / bytes : 0.0; };
    return costs.miss_512k * beyond(512.0 * 1024) + costs.miss_16m * beyond(16.0 * 1024 * 1024);
}

double ntree_model_cost(const NTree& tree, const NTreeCosts& costs, double count_scale) {
    if (tree.empty()) return 0.0;
    return node_model_cost(tree, 0, costs, count_scale, ntree_line_cost(costs, double(tree.bytes()) * count_scale));
}

}  // namespace lsb
