// linespace/ntree_builder.h and the tree's layout (linespace/ntree_node.h): the flattened tree
// is consistent (ranks, slots, child boxes, depths) on every N-tree case, and a dense tree
// holds a record for every child cell and the sparse tree's cells.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "linespace/ntree_builder.h"
#include "linespace/ntree_node.h"
#include "tests/support/ntree_cases.h"

namespace lsb {
namespace {

using namespace lsb::testing;

TEST(NTreeBuilder, FlattenedTreeIsConsistent) {
    for (const NTreeCase& c : ntree_cases()) {
        for (std::uint32_t leaf : {1u, kDefaultMaxLeafPrims}) {
            NTreeBuildConfig config;
            config.n = 3;
            config.max_depth = 3;
            config.max_leaf_prims = leaf;
            const NTree tree = build_ntree(c.scene, config);
            if (tree.empty()) continue;
            const std::string what = c.name + " leaf>" + std::to_string(leaf);
            EXPECT_GT(min_component(tree.root_box.extent()), 0.0f) << what;  // flat scenes are padded
            std::uint32_t deepest = 0;
            for (std::uint32_t i = 0; i < tree.nodes.size(); ++i) {
                const NTreeNode& node = tree.nodes[i];
                deepest = std::max(deepest, node.depth);
                EXPECT_LT(int(node.depth), config.max_depth) << what;
                const OccupancyWord* occ = tree.occupancy_of(i);
                std::uint32_t rank = 0;
                for (std::uint32_t cell = 0; cell < tree.cells_per_node(); ++cell) {
                    if ((cell & 63u) == 0) {
                        ASSERT_EQ(occ[cell >> 6].rank, rank) << what;
                    }
                    if (!NTree::is_occupied(occ, cell)) continue;
                    const std::uint32_t slot = tree.slot_of(node, occ, cell);
                    ASSERT_EQ(slot, node.first_child + rank++) << what;
                    const NTreeChild& child = tree.children[slot];
                    if (child.count == kInnerChild) {
                        const NTreeNode& sub = tree.nodes[child.first];
                        EXPECT_EQ(sub.depth, node.depth + 1) << what;
                        const Aabb box = child_box(node, tree.n, int(cell % 3), int(cell / 3 % 3), int(cell / 9));
                        EXPECT_TRUE(sub.lo == box.lo && sub.hi == box.hi) << what;
                    } else {
                        EXPECT_GT(child.count, 0u) << what;
                        EXPECT_LE(std::uint64_t(child.first) + child.count, tree.prim_ids.size()) << what;
                    }
                }
                const std::size_t end = i + 1 < tree.nodes.size() ? tree.nodes[i + 1].first_child : tree.children.size();
                EXPECT_EQ(end - node.first_child, rank) << what;
            }
            if (leaf == 1 && c.scene.prim_count() >= 100) {
                EXPECT_EQ(deepest, 2u) << what << ": deep tree expected";
            }
        }
    }
}

TEST(NTree, DenseTreeHasEveryChildRecordAndTheSparseTreesCells) {
    const NTreeCase& c = ntree_case("clusters");
    NTreeBuildConfig sparse_config;
    sparse_config.n = 5;
    sparse_config.max_depth = 3;
    sparse_config.max_leaf_prims = 4;
    NTreeBuildConfig dense_config = sparse_config;
    dense_config.dense = true;
    const NTree sparse = build_ntree(c.scene, sparse_config), dense = build_ntree(c.scene, dense_config);
    ASSERT_EQ(dense.nodes.size(), sparse.nodes.size());
    EXPECT_EQ(dense.children.size(), dense.nodes.size() * dense.cells_per_node());
    EXPECT_LT(sparse.children.size(), dense.children.size());
    for (std::uint32_t i = 0; i < dense.nodes.size(); ++i) {
        const OccupancyWord* occ = dense.occupancy_of(i);
        for (std::uint32_t cell = 0; cell < dense.cells_per_node(); ++cell) {
            const NTreeChild& d = dense.children[dense.nodes[i].first_child + cell];
            ASSERT_EQ(d.count != 0, NTree::is_occupied(occ, cell)) << "node " << i << " cell " << cell;
            if (!NTree::is_occupied(occ, cell)) continue;
            const NTreeChild& s = sparse.children[sparse.slot_of(sparse.nodes[i], sparse.occupancy_of(i), cell)];
            EXPECT_EQ(d.count, s.count);
        }
    }
}

}  // namespace
}  // namespace lsb
