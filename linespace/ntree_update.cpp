#include "linespace/ntree_update.h"

#include <algorithm>
#include <bit>
#include <stdexcept>
#include <utility>
#include <vector>

#include "core/budget.h"
#include "core/error.h"
#include "linespace/ntree_builder.h"

namespace lsb {
namespace {

/// A child record of an inner node, by node and cell, with the depth of the node.
using CellRef = PendingMerges::Candidate;

NTreeChild& record(NTree& tree, std::uint32_t node, std::uint32_t cell) {
    return tree.children[tree.nodes[node].first_child + cell];
}

void set_occupied(NTree& tree, std::uint32_t node, std::uint32_t cell, bool occupied) {
    OccupancyWord& w = tree.occupancy[std::size_t(node) * tree.occupancy_words + (cell >> 6)];
    const std::uint64_t bit = std::uint64_t(1) << (cell & 63u);
    w.bits = occupied ? w.bits | bit : w.bits & ~bit;
}

/// Cell `cell` of `node` changes between empty and non-empty; the counts follow later
/// (follow_counts), from the occupancy they hold, remembered here at the node's first change.
void changed(TreeUpdate& u, std::uint32_t node, std::uint32_t cell, bool occupied) {
    if (u.counts) {
        const OccupancyWord* occ = u.tree.occupancy_of(node);
        u.pending->counted_occupancy.try_emplace(node, occ, occ + u.tree.occupancy_words);
    }
    set_occupied(u.tree, node, cell, occupied);
}

/// The counts (and bits) of `node` were set to zero: they hold an empty occupancy now.
void counts_cleared(TreeUpdate& u, std::uint32_t node) {
    u.pending->counted_occupancy[node].assign(u.tree.occupancy_words, OccupancyWord{});
}

/// Every node's counts follow its occupancy: a child's mask added or taken away per cell that
/// differs from the occupancy they hold, once however often the cell changed meanwhile.
void follow_counts(TreeUpdate& u) {
    if (!u.counts) return;
    for (const auto& [node, counted] : u.pending->counted_occupancy) {
        const OccupancyWord* occ = u.tree.occupancy_of(node);
        for (std::uint32_t w = 0; w < u.tree.occupancy_words; ++w)
            for (std::uint64_t diff = counted[w].bits ^ occ[w].bits; diff != 0; diff &= diff - 1) {
                const std::uint32_t cell = w * 64 + std::uint32_t(std::countr_zero(diff));
                u.counts->count_child(*u.spaces, *u.atlas, node, cell, occ[w].bits >> (cell & 63u) & 1u ? 1 : -1);
            }
    }
    u.pending->counted_occupancy.clear();
}

bool is_leaf(const NTreeChild& c) { return c.count != 0 && c.count != kInnerChild; }

std::uint32_t live_count(const NTree& tree, const NTreeChild& leaf) {
    std::uint32_t live = 0;
    for (std::uint64_t s = leaf.first; s < std::uint64_t(leaf.first) + leaf.count; ++s) live += tree.prim_ids[s] != kNoHit;
    return live;
}

/// Calls visit(cell) for every non-empty child cell of `node`, in cell order.
template <class Visit>
void for_each_occupied(const NTree& tree, std::uint32_t node, Visit visit) {
    const OccupancyWord* occ = tree.occupancy_of(node);
    for (std::uint32_t w = 0; w < tree.occupancy_words; ++w)
        for (std::uint64_t bits = occ[w].bits; bits != 0; bits &= bits - 1) visit(w * 64 + std::uint32_t(std::countr_zero(bits)));
}

bool node_is_empty(const NTree& tree, std::uint32_t node) {
    const OccupancyWord* occ = tree.occupancy_of(node);
    for (std::uint32_t w = 0; w < tree.occupancy_words; ++w)
        if (occ[w].bits) return false;
    return true;
}

void set_slot(TreeUpdate& u, std::uint64_t slot, std::uint32_t id) {
    if (slot >= u.tree.prim_ids.size()) u.tree.prim_ids.resize(slot + 1, kNoHit);
    u.tree.prim_ids[slot] = id;
    // Appended slots are copied into the leaf blocks once, when the update ends (follow_ids).
    if (slot < u.tree.leaf_blocks.slots()) u.tree.leaf_blocks.assign(u.scene, slot, id);
}

/// The leaf blocks over the ids as they now are: the slots appended since they last followed.
void follow_ids(TreeUpdate& u) {
    pad_to_blocks(u.tree.prim_ids);
    u.tree.leaf_blocks.follow(u.scene, u.tree.prim_ids, u.tree.leaf_blocks.slots());
}

/// Appends a leaf holding `ids` and `spare` empty slots after them (room to grow); returns its
/// record. The slots a moved leaf leaves behind are no leaf's: compact() drops them.
NTreeChild append_leaf_slots(TreeUpdate& u, const std::vector<std::uint32_t>& ids, std::uint32_t spare) {
    NTree& t = u.tree;
    const std::uint64_t count = ids.size() + spare;
    pad_to_blocks(t.prim_ids);
    const std::uint64_t first = leaf_start(t.prim_ids.size(), count);
    for (std::uint64_t k = 0; k < count; ++k) set_slot(u, first + k, k < ids.size() ? ids[k] : kNoHit);
    if (first + count > 0xffffffffull) throw InputError("N-tree update: more primitive ids than 32-bit indices address");
    return {std::uint32_t(first), std::uint32_t(count)};
}

std::vector<std::uint32_t> live_ids(const NTree& tree, const NTreeChild& leaf) {
    std::vector<std::uint32_t> ids;
    for (std::uint64_t s = leaf.first; s < std::uint64_t(leaf.first) + leaf.count; ++s)
        if (tree.prim_ids[s] != kNoHit) ids.push_back(tree.prim_ids[s]);
    return ids;
}

// ---------------------------------------------------------------------------------------------
// Removal, and inner nodes merged back into leaves

/// The primitives per child cell of `node` whose geometry overlaps it (the build's binning),
/// in the order of `prims`: ascending ids, when they are (as the callers keep them).
ChildBins bin_by_cell(const TreeUpdate& u, std::uint32_t node, std::span<const std::uint32_t> prims) {
    return bin_into_children(u.scene, u.tree.nodes[node], u.tree.n, u.tree.margin, prims);
}

/// Calls visit(cell, prims) once per non-empty cell of the bins, with that cell's primitives.
template <class Visit>
void for_each_cell(const ChildBins& bins, Visit visit) {
    for (std::size_t k = 0; k < bins.cells.size(); ++k)
        visit(bins.cells[k], std::span<const std::uint32_t>(bins.prims).subspan(bins.offsets[k], bins.offsets[k + 1] - bins.offsets[k]));
}

/// Takes `prims` out of the subtree of `node`, all at once as a build bins them: each leaf is
/// read once however many of them it holds.
void remove_below(TreeUpdate& u, std::uint32_t node, std::span<const std::uint32_t> prims,
                  std::vector<CellRef>& inner_touched) {
    NTree& t = u.tree;
    for_each_cell(bin_by_cell(u, node, prims), [&](std::uint32_t cell, std::span<const std::uint32_t> here) {
        const NTreeChild child = record(t, node, cell);
        if (child.count == 0) return;
        if (child.count == kInnerChild) {
            remove_below(u, child.first, here, inner_touched);
            if (node_is_empty(t, child.first)) {  // unreachable now: free for a later split
                record(t, node, cell) = {0, 0};
                changed(u, node, cell, false);
            } else {
                inner_touched.push_back({node, cell, t.nodes[node].depth});
            }
            return;
        }
        for (std::uint64_t s = child.first; s < std::uint64_t(child.first) + child.count; ++s)
            if (t.prim_ids[s] != kNoHit && std::binary_search(here.begin(), here.end(), t.prim_ids[s]))
                set_slot(u, s, kNoHit);
        if (live_count(t, child) == 0) {  // its slots are holes already
            record(t, node, cell) = {0, 0};
            changed(u, node, cell, false);
        }
    });
}

/// The distinct primitives below inner node `node`, or false when there are more than `limit`
/// slots' worth (the walk stops there).
bool gather_subtree(const NTree& t, std::uint32_t node, std::size_t limit, std::vector<std::uint32_t>& ids) {
    bool within = true;
    for_each_occupied(t, node, [&](std::uint32_t cell) {
        const NTreeChild c = t.children[t.nodes[node].first_child + cell];
        if (!within) return;
        if (c.count == kInnerChild) {
            within = gather_subtree(t, c.first, limit, ids);
            return;
        }
        for (std::uint64_t s = c.first; s < std::uint64_t(c.first) + c.count; ++s)
            if (t.prim_ids[s] != kNoHit) ids.push_back(t.prim_ids[s]);
        within = ids.size() <= limit;
    });
    return within;
}

/// Clears the subtree of inner node `node`, no longer reached: empty records, no occupancy,
/// zero counts and bits, so that unreachable nodes hold nothing until a split reuses them.
void release_subtree(TreeUpdate& u, std::uint32_t node) {
    NTree& t = u.tree;
    for_each_occupied(t, node, [&](std::uint32_t cell) {
        NTreeChild& c = t.children[t.nodes[node].first_child + cell];
        if (c.count == kInnerChild) release_subtree(u, c.first);
        c = {0, 0};
    });
    std::fill_n(t.occupancy.begin() + std::size_t(node) * t.occupancy_words, t.occupancy_words, OccupancyWord{});
    if (u.counts) u.counts->clear_node(*u.spaces, node), counts_cleared(u, node);
}

/// The build's rule, undone: an inner child that holds no more than the split threshold of
/// distinct primitives becomes a leaf of them. Its subtree is left unreachable, for reuse.
void merge_if_small(TreeUpdate& u, const CellRef& at) {
    NTree& t = u.tree;
    const NTreeChild child = record(t, at.node, at.cell);
    if (child.count != kInnerChild) return;
    std::vector<std::uint32_t> ids;
    // Slots overcount primitives that span cells; past this many do not sort to find out.
    const std::size_t limit = std::max<std::size_t>(8 * std::size_t(t.max_leaf_prims), 1024);
    if (!gather_subtree(t, child.first, limit, ids)) return;
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    if (ids.size() > t.max_leaf_prims || ids.empty()) return;
    release_subtree(u, child.first);
    record(t, at.node, at.cell) = append_leaf_slots(u, ids, 0);
}

// ---------------------------------------------------------------------------------------------
// Insertion, and leaves split into inner nodes

/// Puts `prims` into the subtree of `node`, all at once: each leaf takes its new primitives into
/// the holes removals left, or moves once to the end with a quarter more room.
void insert_below(TreeUpdate& u, std::uint32_t node, std::span<const std::uint32_t> prims,
                  std::vector<CellRef>& leaves_touched) {
    NTree& t = u.tree;
    for_each_cell(bin_by_cell(u, node, prims), [&](std::uint32_t cell, std::span<const std::uint32_t> here) {
        const NTreeChild child = record(t, node, cell);
        if (child.count == kInnerChild) {
            insert_below(u, child.first, here, leaves_touched);
            return;
        }
        leaves_touched.push_back({node, cell, t.nodes[node].depth});
        if (child.count == 0) {  // a new leaf
            record(t, node, cell) = append_leaf_slots(u, {here.begin(), here.end()}, 0);
            changed(u, node, cell, true);
            return;
        }
        std::size_t k = 0;
        for (std::uint64_t s = child.first; s < std::uint64_t(child.first) + child.count && k < here.size(); ++s)
            if (t.prim_ids[s] == kNoHit) set_slot(u, s, here[k++]);
        if (k == here.size()) return;
        std::vector<std::uint32_t> ids = live_ids(t, child);
        ids.insert(ids.end(), here.begin() + std::ptrdiff_t(k), here.end());
        record(t, node, cell) = append_leaf_slots(u, ids, std::uint32_t(ids.size() / 4));
    });
}

/// A fresh inner node over `box`, at `depth`: a node no record reaches any more, cleared, or a
/// new one. Its children are empty records, its occupancy and line space zero.
std::uint32_t new_inner_node(TreeUpdate& u, std::vector<std::uint32_t>& free_nodes, const Aabb& box,
                             std::uint32_t depth) {
    NTree& t = u.tree;
    NTreeNode fresh = make_ntree_node(box, t.n, depth);
    std::uint32_t node;
    if (!free_nodes.empty()) {
        node = free_nodes.back();
        free_nodes.pop_back();
        fresh.first_child = t.nodes[node].first_child;
        t.nodes[node] = fresh;
        std::fill_n(t.children.begin() + fresh.first_child, t.cells_per_node(), NTreeChild{0, 0});
        std::fill_n(t.occupancy.begin() + std::size_t(node) * t.occupancy_words, t.occupancy_words, OccupancyWord{});
        if (u.counts) u.counts->clear_node(*u.spaces, node), counts_cleared(u, node);
        return node;
    }
    node = std::uint32_t(t.nodes.size());
    fresh.first_child = std::uint32_t(t.children.size());
    t.nodes.push_back(fresh);
    t.children.resize(t.children.size() + t.cells_per_node(), NTreeChild{0, 0});
    t.occupancy.resize(t.occupancy.size() + t.occupancy_words, OccupancyWord{});
    if (u.counts) u.counts->add_node(*u.spaces), counts_cleared(u, node);
    if (t.children.size() > 0xffffffffull) throw InputError("N-tree update: more child slots than 32-bit indices address");
    return node;
}

/// The inner nodes no record reaches: the root's subtree is what the tree is.
std::vector<std::uint32_t> unreachable_nodes(const NTree& t) {
    std::vector<char> reached(t.nodes.size(), 0);
    std::vector<std::uint32_t> stack = {0};
    while (!stack.empty()) {
        const std::uint32_t node = stack.back();
        stack.pop_back();
        reached[node] = 1;
        for_each_occupied(t, node, [&](std::uint32_t cell) {
            const NTreeChild c = t.children[t.nodes[node].first_child + cell];
            if (c.count == kInnerChild) stack.push_back(c.first);
        });
    }
    std::vector<std::uint32_t> out;
    for (std::uint32_t node = std::uint32_t(t.nodes.size()); node-- > 1;)
        if (!reached[node]) out.push_back(node);
    return out;
}

/// The build's split rule for child `cell` of a node at `depth` holding `count` primitives.
bool splits(const NTree& t, const Aabb& box, std::uint32_t depth, std::size_t count) {
    return int(depth) + 1 < t.max_depth && count > t.max_leaf_prims &&
           min_component(box.extent()) / float(t.n) >= 2.0f * t.margin;
}

/// Leaf `at` split into an inner node whose children bin its primitives as a build does,
/// recursively while they are over the threshold.
void split(TreeUpdate& u, std::vector<std::uint32_t>& free_nodes, const CellRef& at) {
    NTree& t = u.tree;
    const NTreeChild leaf = record(t, at.node, at.cell);
    const std::uint32_t n = std::uint32_t(t.n), c = at.cell;
    const Aabb box = child_box(t.nodes[at.node], t.n, int(c % n), int(c / n % n), int(c / (n * n)));
    std::vector<std::uint32_t> ids = live_ids(t, leaf);
    std::sort(ids.begin(), ids.end());  // holes filled out of order
    const std::uint32_t node = new_inner_node(u, free_nodes, box, at.depth + 1);
    record(t, at.node, at.cell) = {node, kInnerChild};  // still non-empty: the parent's counts stay

    for_each_cell(bin_by_cell(u, node, ids), [&](std::uint32_t cell, std::span<const std::uint32_t> here) {
        record(t, node, cell) = append_leaf_slots(u, {here.begin(), here.end()}, 0);
        changed(u, node, cell, true);
        const Aabb child = child_box(t.nodes[node], t.n, int(cell % n), int(cell / n % n), int(cell / (n * n)));
        if (splits(t, child, at.depth + 1, here.size())) split(u, free_nodes, {node, cell, at.depth + 1});
    });
}

void split_if_large(TreeUpdate& u, std::vector<std::uint32_t>& free_nodes, bool& found_free, const CellRef& at) {
    NTree& t = u.tree;
    const NTreeChild leaf = record(t, at.node, at.cell);
    if (!is_leaf(leaf)) return;
    const std::uint32_t n = std::uint32_t(t.n), c = at.cell;
    const Aabb box = child_box(t.nodes[at.node], t.n, int(c % n), int(c / n % n), int(c / (n * n)));
    if (!splits(t, box, at.depth, live_count(t, leaf))) return;
    if (!found_free) free_nodes = unreachable_nodes(t), found_free = true;
    split(u, free_nodes, at);
}

// ---------------------------------------------------------------------------------------------
// Compaction: the ids of reachable leaves, holes and moved leaves' old slots dropped

/// Every leaf record the root reaches.
void reachable_leaves(NTree& t, std::uint32_t node, std::vector<NTreeChild*>& out) {
    for_each_occupied(t, node, [&](std::uint32_t cell) {
        NTreeChild& c = t.children[t.nodes[node].first_child + cell];
        if (c.count == kInnerChild) reachable_leaves(t, c.first, out);
        else out.push_back(&c);
    });
}

/// Rewrites the id array without holes once the slots no leaf uses are more than a fifth of
/// it (so the array stays within 1.25x of what its leaves hold), then has the leaf blocks follow
/// the ids, and trims vectors that grew.
void compact(TreeUpdate& u) {
    NTree& t = u.tree;
    std::vector<NTreeChild*> leaves;
    reachable_leaves(t, 0, leaves);
    std::uint64_t compacted = 0;  // the slots the leaves' ids take laid out afresh
    for (const NTreeChild* leaf : leaves) {
        const std::uint32_t live = live_count(t, *leaf);
        compacted = leaf_start(compacted, live) + live;
    }
    if (4 * t.prim_ids.size() > 5 * compacted) {
        std::vector<std::uint32_t> ids;
        ids.reserve(compacted + kBlockLanes);
        for (NTreeChild* leaf : leaves) {
            const std::vector<std::uint32_t> held = live_ids(t, *leaf);
            *leaf = {std::uint32_t(append_leaf(ids, held.data(), held.data() + held.size())), std::uint32_t(held.size())};
        }
        pad_to_blocks(ids);
        ids.shrink_to_fit();
        t.prim_ids = std::move(ids);
        t.leaf_blocks.follow(u.scene, t.prim_ids, 0);  // in the blocks' memory, already mapped
    } else {
        follow_ids(u);
    }
    trim_capacity(t.nodes), trim_capacity(t.children), trim_capacity(t.occupancy), trim_capacity(t.prim_ids);
    t.leaf_blocks.trim();
    if (u.counts) u.counts->trim(*u.spaces);
}

/// Drops the inner nodes no record reaches once they are more than a fifth of the nodes (a
/// tree that shrank): the reachable ones keep their order, their child records, occupancy and
/// line spaces move with them, and inner records point at the new indices.
void compact_nodes(TreeUpdate& u) {
    NTree& t = u.tree;
    const std::vector<std::uint32_t> unreachable = unreachable_nodes(t);
    if (4 * t.nodes.size() <= 5 * (t.nodes.size() - unreachable.size())) return;
    std::vector<std::uint32_t> new_index(t.nodes.size(), 0), kept;
    std::vector<char> dropped(t.nodes.size(), 0);
    for (const std::uint32_t node : unreachable) dropped[node] = 1;
    for (std::uint32_t node = 0; node < t.nodes.size(); ++node)
        if (!dropped[node]) new_index[node] = std::uint32_t(kept.size()), kept.push_back(node);
    const std::uint32_t cells = t.cells_per_node();
    std::vector<NTreeNode> nodes;
    std::vector<NTreeChild> children;
    std::vector<OccupancyWord> occupancy;
    nodes.reserve(kept.size()), children.reserve(std::size_t(kept.size()) * cells);
    occupancy.reserve(std::size_t(kept.size()) * t.occupancy_words);
    for (const std::uint32_t old : kept) {
        nodes.push_back(t.nodes[old]);
        nodes.back().first_child = std::uint32_t(children.size());
        for (std::uint32_t c = 0; c < cells; ++c) {
            NTreeChild child = t.children[t.nodes[old].first_child + c];
            if (child.count == kInnerChild) child.first = new_index[child.first];
            children.push_back(child);
        }
        const OccupancyWord* occ = t.occupancy_of(old);
        occupancy.insert(occupancy.end(), occ, occ + t.occupancy_words);
    }
    t.nodes = std::move(nodes), t.children = std::move(children), t.occupancy = std::move(occupancy);
    if (u.counts) u.counts->keep_nodes(*u.spaces, kept);
}

void sort_deepest_first(std::vector<CellRef>& refs) {
    std::sort(refs.begin(), refs.end(), [](const CellRef& a, const CellRef& b) {
        return a.depth != b.depth ? a.depth > b.depth : a.node != b.node ? a.node < b.node : a.cell < b.cell;
    });
    refs.erase(std::unique(refs.begin(), refs.end(),
                           [](const CellRef& a, const CellRef& b) { return a.node == b.node && a.cell == b.cell; }),
               refs.end());
}

/// Merges the inner children of `candidates` that a build would make leaves, deepest first so
/// that a merged child can let its parent merge.
void merge_small_nodes(TreeUpdate& u, std::vector<CellRef>& candidates) {
    sort_deepest_first(candidates);
    for (const CellRef& at : candidates) merge_if_small(u, at);
}

void check(const TreeUpdate& u) {
    if (!u.tree.dense) throw std::logic_error("an N-tree updated in place must be dense");
    if (u.tree.empty()) throw InputError("the structure was built over no primitive: build it again");
}

}  // namespace

void remove_primitives(TreeUpdate& update, std::span<const std::uint32_t> prims) {
    check(update);
    PendingMerges own;  // without a move's: merged and counted before the removal returns
    TreeUpdate u = update;
    if (!u.pending) u.pending = &own;
    std::vector<std::uint32_t> sorted(prims.begin(), prims.end());  // a leaf is searched for them
    std::sort(sorted.begin(), sorted.end());
    std::vector<CellRef> inner_touched;
    remove_below(u, 0, sorted, inner_touched);
    if (update.pending) {  // merged after the insert that follows: what comes back need not split again
        u.pending->merge_candidates.insert(u.pending->merge_candidates.end(), inner_touched.begin(), inner_touched.end());
        return;
    }
    merge_small_nodes(u, inner_touched);
    follow_counts(u);
    follow_ids(u);
}

void insert_primitives(TreeUpdate& update, std::span<const std::uint32_t> prims) {
    check(update);
    PendingMerges own;
    TreeUpdate u = update;
    if (!u.pending) u.pending = &own;
    std::vector<std::uint32_t> binned;
    const Aabb& root = u.tree.root_box;
    for (const std::uint32_t prim : prims) {
        if (prim < u.scene.triangle_count() && u.scene.degenerate[prim]) continue;  // never hit, never binned
        const Aabb b = u.scene.prim_bounds(prim);
        if (!(root.contains(b.lo) && root.contains(b.hi)))
            throw InputError("primitive " + std::to_string(prim) +
                             " moved outside the structure's root box: build the structure again");
        binned.push_back(prim);
    }
    std::sort(binned.begin(), binned.end());  // leaves in id order, as a build makes them
    std::vector<CellRef> leaves_touched;
    insert_below(u, 0, binned, leaves_touched);
    sort_deepest_first(leaves_touched);
    std::vector<std::uint32_t> free_nodes;
    bool found_free = false;
    for (const CellRef& at : leaves_touched) split_if_large(u, free_nodes, found_free, at);
    std::vector<CellRef> candidates = std::exchange(u.pending->merge_candidates, {});
    merge_small_nodes(u, candidates);
    follow_counts(u);
    compact_nodes(u);
    pad_to_blocks(u.tree.prim_ids);
    compact(u);  // and the leaf blocks follow the ids
}

}  // namespace lsb
