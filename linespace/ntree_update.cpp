#include "linespace/ntree_update.h"

#include <stdexcept>
#include <vector>

#include "core/error.h"

namespace lsb {
namespace {

NTreeChild& record(NTree& tree, std::uint32_t node, std::uint32_t cell) {
    return tree.children[tree.nodes[node].first_child + cell];
}

void set_occupied(NTree& tree, std::uint32_t node, std::uint32_t cell, bool occupied) {
    OccupancyWord& w = tree.occupancy[std::size_t(node) * tree.occupancy_words + (cell >> 6)];
    const std::uint64_t bit = std::uint64_t(1) << (cell & 63u);
    w.bits = occupied ? w.bits | bit : w.bits & ~bit;
}

/// Cell `cell` of `node` changes between empty and non-empty: occupancy and line space follow.
void changed(TreeUpdate& u, std::uint32_t node, std::uint32_t cell, bool occupied) {
    set_occupied(u.tree, node, cell, occupied);
    if (u.counts) u.counts->count_child(*u.spaces, *u.atlas, node, cell, occupied ? 1 : -1);
}

bool leaf_is_empty(const NTree& tree, const NTreeChild& leaf) {
    for (std::uint64_t s = leaf.first; s < std::uint64_t(leaf.first) + leaf.count; ++s)
        if (tree.prim_ids[s] != kNoHit) return false;
    return true;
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
    u.tree.leaf_blocks.assign(u.scene, slot, id);
}

void remove_from(TreeUpdate& u, std::uint32_t node, std::uint32_t prim, std::vector<std::uint32_t>& cells) {
    NTree& t = u.tree;
    child_cells_of(u.scene, t.nodes[node], t.n, t.margin, prim, cells);
    const std::vector<std::uint32_t> here = cells;  // the recursion reuses `cells`
    for (const std::uint32_t cell : here) {
        const NTreeChild child = record(t, node, cell);
        if (child.count == 0) continue;
        if (child.count == kInnerChild) {
            remove_from(u, child.first, prim, cells);
            if (node_is_empty(t, child.first)) {  // left in the node array, unreachable
                record(t, node, cell) = {0, 0};
                changed(u, node, cell, false);
            }
            continue;
        }
        for (std::uint64_t s = child.first; s < std::uint64_t(child.first) + child.count; ++s)
            if (t.prim_ids[s] == prim) set_slot(u, s, kNoHit);
        if (leaf_is_empty(t, child)) {
            record(t, node, cell) = {0, 0};
            changed(u, node, cell, false);
        }
    }
}

void insert_into(TreeUpdate& u, std::uint32_t node, std::uint32_t prim, std::vector<std::uint32_t>& cells) {
    NTree& t = u.tree;
    child_cells_of(u.scene, t.nodes[node], t.n, t.margin, prim, cells);
    const std::vector<std::uint32_t> here = cells;
    for (const std::uint32_t cell : here) {
        const NTreeChild child = record(t, node, cell);
        if (child.count == kInnerChild) {
            insert_into(u, child.first, prim, cells);
            continue;
        }
        if (child.count == 0) {  // a new leaf of one primitive
            pad_to_blocks(t.prim_ids);
            const std::uint64_t first = leaf_start(t.prim_ids.size(), 1);
            set_slot(u, first, prim);
            record(t, node, cell) = {std::uint32_t(first), 1};
            changed(u, node, cell, true);
            continue;
        }
        bool placed = false;  // a hole a removal left, else the leaf moves to the end, compacted
        for (std::uint64_t s = child.first; s < std::uint64_t(child.first) + child.count && !placed; ++s)
            if (t.prim_ids[s] == kNoHit) set_slot(u, s, prim), placed = true;
        if (placed) continue;
        std::vector<std::uint32_t> ids(t.prim_ids.begin() + child.first, t.prim_ids.begin() + child.first + child.count);
        ids.push_back(prim);
        pad_to_blocks(t.prim_ids);
        const std::uint64_t first = leaf_start(t.prim_ids.size(), ids.size());
        for (std::uint64_t s = child.first; s < std::uint64_t(child.first) + child.count; ++s) set_slot(u, s, kNoHit);
        for (std::size_t k = 0; k < ids.size(); ++k) set_slot(u, first + k, ids[k]);
        record(t, node, cell) = {std::uint32_t(first), std::uint32_t(ids.size())};
    }
}

void check(const TreeUpdate& u) {
    if (!u.tree.dense) throw std::logic_error("an N-tree updated in place must be dense");
    if (u.tree.empty()) throw InputError("the structure was built over no primitive: build it again");
}

}  // namespace

void remove_primitives(TreeUpdate& u, std::span<const std::uint32_t> prims) {
    check(u);
    std::vector<std::uint32_t> cells;
    for (const std::uint32_t prim : prims) remove_from(u, 0, prim, cells);
}

void insert_primitives(TreeUpdate& u, std::span<const std::uint32_t> prims) {
    check(u);
    std::vector<std::uint32_t> cells;
    const Aabb& root = u.tree.root_box;
    for (const std::uint32_t prim : prims) {
        if (prim < u.scene.triangle_count() && u.scene.degenerate[prim]) continue;  // never hit, never binned
        const Aabb b = u.scene.prim_bounds(prim);
        if (!(root.contains(b.lo) && root.contains(b.hi)))
            throw InputError("primitive " + std::to_string(prim) +
                             " moved outside the structure's root box: build the structure again");
        insert_into(u, 0, prim, cells);
    }
    pad_to_blocks(u.tree.prim_ids);
    u.tree.leaf_blocks.assign(u.scene, u.tree.prim_ids.size() - 1, u.tree.prim_ids.back());
}

}  // namespace lsb
