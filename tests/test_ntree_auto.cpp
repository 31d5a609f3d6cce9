// auto=1 (linespace/ntree_auto.h; DESIGN.md, "auto=1: the cost model"): the model's price of
// a tree, the split rule's direction, the choice of N, the structure's keys and settings, and
// that the structure builds the tree it chose.
// Exactness against the brute force is the conformance suite's (test_conformance.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "core/error.h"
#include "harness/registry.h"
#include "linespace/ntree_auto.h"
#include "linespace/ntree_builder.h"
#include "tests/support/test_scenes.h"

namespace lsb {
namespace {

using namespace lsb::testing;

/// Deepest level of inner nodes (root 0), and the largest leaf.
int deepest(const NTree& t) {
    int d = 0;
    for (const NTreeNode& n : t.nodes) d = std::max(d, int(n.depth));
    return d;
}
std::uint32_t largest_leaf(const NTree& t) {
    std::uint32_t most = 0;
    for (const NTreeChild& c : t.children)
        if (c.count != kInnerChild) most = std::max(most, c.count);
    return most;
}

NTreeBuildConfig by_cost(int n, int d, NTreeCosts costs = {}) {
    NTreeBuildConfig c;
    c.n = n;
    c.max_depth = d;
    c.by_cost = true;
    c.costs = costs;
    return c;
}

}  // namespace

TEST(NTreeAuto, TheModelPricesEveryWalkCellLeafAndPrimitiveByItsChance) {
    const Scene scene = triangle_soup(3, 40, 0.05f);
    NTreeBuildConfig fixed;
    fixed.n = 2, fixed.max_depth = 1;  // the root and its leaves
    const NTree tree = build_ntree(scene, fixed);
    const NTreeCosts costs{10, 1, 3, 0.5};
    double expected = costs.walk + 2 * costs.cell;
    for (const NTreeChild& c : tree.children) expected += 0.25 * (costs.leaf + costs.prim * c.count);
    EXPECT_NEAR(ntree_model_cost(tree, costs), expected, 1e-9 * expected);
    // Each primitive counted k times (a sample's tree): the primitives' part k times over.
    double refs = 0;
    for (const NTreeChild& c : tree.children) refs += c.count;
    EXPECT_NEAR(ntree_model_cost(tree, costs, 4) - ntree_model_cost(tree, costs), 0.25 * costs.prim * refs * 3, 1e-9 * expected);
    EXPECT_EQ(ntree_model_cost(NTree{}, costs), 0.0);
}

TEST(NTreeAuto, NodesSplitWhilePrimitivesCostMoreThanCellsAndStopAtTheCap) {
    const Scene scene = triangle_soup(5, 3000, 0.01f);
    // Primitives dear: split wherever more than one shares a leaf, down to the cap d = 4.
    const NTree dear = build_ntree(scene, by_cost(4, 4, {1, 1, 1, 1000}));
    EXPECT_EQ(deepest(dear), 3);
    // Primitives free: nothing under the root pays.
    const NTree free = build_ntree(scene, by_cost(4, 4, {1, 1, 1, 0}));
    EXPECT_EQ(deepest(free), 0);
    // The calibrated model lands between: deeper than the root, leaves far below the fixed
    // threshold's 128 primitives on this uniform soup.
    const NTree model = build_ntree(scene, by_cost(4, 8));
    EXPECT_GT(deepest(model), 0);
    EXPECT_LT(largest_leaf(model), 128u);
}

TEST(NTreeAuto, ChoosesTheCheapestCandidateOverASampleAndBuildsIt) {
    const Scene scene = triangle_soup(7, 40000, 0.004f);
    NTreeBuildConfig base = by_cost(9, 5);
    const NTreeAutoChoice choice = choose_ntree_n(scene, base);
    ASSERT_EQ(choice.tried.size(), std::size_t(9 - kAutoMinN + 1));
    EXPECT_EQ(choice.tried.front().first, kAutoMinN);
    EXPECT_EQ(choice.tried.back().first, 9);
    EXPECT_EQ(choice.sample_stride, 40000u / kAutoSamplePrims);
    const auto cheapest = std::min_element(choice.tried.begin(), choice.tried.end(),
                                           [](const auto& a, const auto& b) { return a.second < b.second; });
    EXPECT_EQ(choice.n, cheapest->first);
    for (const auto& [n, cost] : choice.tried) EXPECT_TRUE(std::isfinite(cost) && cost > 0) << n;
    EXPECT_NE(choice.settings().find("auto_N=" + std::to_string(choice.n) + ",auto_tried=4..9,"), std::string::npos)
        << choice.settings();
    // A cap below kAutoMinN is the one candidate.
    base.n = 3;
    EXPECT_EQ(choose_ntree_n(scene, base).n, 3);
}

TEST(NTreeAuto, ACandidateWhoseReferencesExplodeIsDropped) {
    // Big overlapping triangles, primitives priced dear: every candidate splits to its cap and
    // each triangle lands in ever more cells, past kAutoMaxRefsPerPrim references each.
    const Scene scene = triangle_soup(11, 400, 0.9f);
    const NTreeAutoChoice choice = choose_ntree_n(scene, by_cost(6, 8, {1, 1, 1, 1e6}));
    ASSERT_EQ(choice.tried.size(), 3u);
    for (const auto& [n, cost] : choice.tried) EXPECT_TRUE(std::isinf(cost)) << n;
    EXPECT_EQ(choice.n, 6);  // every candidate dropped: the cap itself
    // The same scene at the calibrated costs keeps its candidates.
    for (const auto& [n, cost] : choose_ntree_n(scene, by_cost(6, 3)).tried) EXPECT_TRUE(std::isfinite(cost)) << n;
}

TEST(NTreeAuto, TheStructureSaysWhatItChoseAndRefusesKeysTheModelDecides) {
    const Scene scene = triangle_soup(9, 2000, 0.02f);
    const std::unique_ptr<Accel> accel = make_accel(parse_accel_spec("ntree:N=10,d=6,auto=1"));
    EXPECT_EQ(accel->spec(), "ntree:N=10,d=6,auto=1");
    accel->build(scene, {1, 0});
    EXPECT_NE(accel->settings().find("auto_N="), std::string::npos) << accel->settings();
    EXPECT_NE(accel->settings().find("auto_tried=4..10"), std::string::npos) << accel->settings();
    EXPECT_FALSE(accel->updatable());
    EXPECT_EQ(make_accel(parse_accel_spec("linespace:N=6,d=4,mode=table,auto=1"))->spec(),
              "linespace:N=6,d=4,mode=table,auto=1");
    for (const char* refused : {"ntree:leaf=16,auto=1", "linespace:mode=table,M=4,auto=1", "linespace:count=1,auto=1"})
        EXPECT_THROW(make_accel(parse_accel_spec(refused)), InputError) << refused;
}

namespace {

/// The parts of Accel::memory() and the counts of Accel::shape() that the tree's N and its
/// splits decide, computed from the tree itself.
std::vector<std::pair<std::string, std::uint64_t>> layout_of(const NTree& t) {
    return {{"nodes", t.node_bytes()},
            {"primitive ids", t.prim_id_bytes()},
            {"inner nodes", t.nodes.size()},
            {"child records", t.children.size()}};
}
std::vector<std::pair<std::string, std::uint64_t>> layout_of(const Accel& accel) {
    std::vector<std::pair<std::string, std::uint64_t>> out;
    for (const auto& part : accel.memory().parts)
        if (part.first == "nodes" || part.first == "primitive ids") out.push_back(part);
    for (const auto& item : accel.shape())
        if (item.first == "inner nodes" || item.first == "child records") out.push_back(item);
    return out;
}

/// Builds `ntree:N=cap,d=d,auto=1` over the scene and expects the tree of the N the model chose,
/// split by the model, as build_ntree makes it; returns that N.
int expect_builds_its_choice(const Scene& scene, int cap, int d) {
    const std::unique_ptr<Accel> accel =
        make_accel(parse_accel_spec("ntree:N=" + std::to_string(cap) + ",d=" + std::to_string(d) + ",auto=1"));
    accel->build(scene, {1, 0});
    NTreeBuildConfig config = by_cost(cap, d);
    config.n = choose_ntree_n(scene, config).n;
    EXPECT_NE(accel->settings().find("auto_N=" + std::to_string(config.n) + ","), std::string::npos)
        << accel->settings();
    EXPECT_EQ(layout_of(*accel), layout_of(build_ntree(scene, config))) << "cap " << cap << ", chosen N=" << config.n;
    return config.n;
}

}  // namespace

TEST(NTreeAuto, TheStructureBuildsTheCandidateItsModelPricedCheapest) {
    // The choice is the cheapest candidate (above); this is that the structure then builds
    // that candidate over all the primitives, split by the model: neither the cap's N ...
    const Scene soup = triangle_soup(9, 2000, 0.02f);
    const int chosen = expect_builds_its_choice(soup, 10, 6);
    ASSERT_NE(chosen, 10) << "the cap is the cheapest here: a build at the cap would pass";
    NTreeBuildConfig config = by_cost(chosen, 6);
    EXPECT_NE(layout_of(build_ntree(soup, by_cost(10, 6))), layout_of(build_ntree(soup, config)));
    // ... nor the leaf threshold's splits (47 primitives a cell: the threshold splits nothing).
    const Scene dense = triangle_soup(5, 3000, 0.01f);
    ASSERT_EQ(expect_builds_its_choice(dense, 4, 8), 4);
    config = by_cost(4, 8);
    NTreeBuildConfig by_threshold = config;
    by_threshold.by_cost = false;
    EXPECT_NE(layout_of(build_ntree(dense, by_threshold)), layout_of(build_ntree(dense, config)));
}

}  // namespace lsb
