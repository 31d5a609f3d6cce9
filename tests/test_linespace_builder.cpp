// linespace/linespace_builder.h: the line spaces of a share (`linespace:share=P`) store at most
// the share, a selected node's bits are the paper's, the selection does not depend on the
// thread count, and the structure with a share traces bit for bit as the brute force.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "baselines/bruteforce_accel.h"
#include "harness/trace.h"
#include "linespace/linespace_accel.h"
#include "linespace/linespace_builder.h"
#include "linespace/mask_atlas.h"
#include "linespace/ntree_builder.h"
#include "tests/support/bit_exact.h"
#include "tests/support/ntree_cases.h"

#include <tbb/task_arena.h>

namespace lsb {
namespace {

using namespace lsb::testing;

std::uint64_t part(const MemoryReport& m, const std::string& name) {
    for (const auto& p : m.parts)
        if (p.first == name) return p.second;
    ADD_FAILURE() << "no memory part '" << name << "'";
    return 0;
}

constexpr int kShares[] = {1, 10, 100};
constexpr int kModerateShare = 25;

TEST(LineSpaceShare, AgreesBitForBitWithBruteForce) {
    for (const NTreeCase& c : ntree_cases()) {
        auto brute = make_bruteforce_accel();
        brute->build(c.scene, {});
        const Answers ref = trace_answers(*brute, c.rays);
        for (int n : {3, 4, 7}) {
            for (int d : {2, 3}) {
                for (std::uint32_t leaf : {1u, kDefaultMaxLeafPrims}) {
                    for (int share : kShares) {
                        auto accel = make_ntree_accel(n, d, true, leaf, share);
                        accel->build(c.scene, {});
                        const std::string what = c.name + " " + accel->spec() + " leaf>" + std::to_string(leaf);
                        TraceCounters counters;
                        expect_bit_exact(ref, trace_answers(*accel, c.rays), c.rays, what);
                        expect_bit_exact(ref, trace_answers(*accel, c.rays, &counters), c.rays, what + " (counting)");
                        EXPECT_LE(counters.ls_skips, counters.ls_lookups) << what;
                    }
                }
            }
        }
    }
}

/// The trees the share tests select from: every non-empty case, shallow and deep.
template <class F>
void for_each_tree(F&& f) {
    for (const NTreeCase& c : ntree_cases()) {
        for (int n : {3, 4, 7}) {
            for (std::uint32_t leaf : {1u, kDefaultMaxLeafPrims}) {
                NTreeBuildConfig config;
                config.n = n;
                config.max_depth = 3;
                config.max_leaf_prims = leaf;
                const NTree tree = build_ntree(c.scene, config);
                if (tree.empty()) continue;
                f(tree, c.name + " N=" + std::to_string(n) + " leaf>" + std::to_string(leaf));
            }
        }
    }
}

TEST(LineSpaceShare, StoresAtMostTheShareAndZeroStoresEveryInnerNode) {
    for_each_tree([](const NTree& tree, const std::string& what) {
        const MaskAtlas atlas(tree.n);
        const LineSpaces all = build_line_spaces(tree, atlas, 0);
        ASSERT_EQ(all.stored(), tree.nodes.size()) << what;
        for (std::uint32_t i = 0; i < tree.nodes.size(); ++i)
            ASSERT_EQ(all.of(i), all.bits.data() + std::size_t(i) * all.words_per_node) << what;
        const std::uint64_t tree_bytes = tree.bytes();
        std::uint32_t previous = 0;
        for (int share : {1, 5, 10, 25, 100, 1000}) {
            const LineSpaces ls = build_line_spaces(tree, atlas, share);
            const std::string at = what + " share=" + std::to_string(share);
            EXPECT_LE(ls.bytes() + ls.index_bytes(), tree_bytes * std::uint64_t(share) / 100) << at;
            EXPECT_GE(ls.stored(), previous) << at << ": a larger share keeps the nodes of a smaller one";
            previous = ls.stored();
            if (ls.stored() == 0) {
                EXPECT_EQ(ls.index_bytes(), 0u) << at;
                continue;
            }
            // A selected node's line space is the paper's, bit for bit.
            std::uint32_t stored = 0;
            for (std::uint32_t i = 0; i < tree.nodes.size(); ++i) {
                const std::uint64_t* bits = ls.of(i);
                if (!bits) continue;
                ++stored;
                ASSERT_TRUE(std::equal(bits, bits + ls.words_per_node, all.of(i))) << at << " node " << i;
            }
            EXPECT_EQ(stored, ls.stored()) << at;
        }
    });
}

TEST(LineSpaceShare, SelectionDoesNotDependOnTheThreadCount) {
    for_each_tree([](const NTree& tree, const std::string& what) {
        const MaskAtlas atlas(tree.n);
        LineSpaces one, two;
        tbb::task_arena(1).execute([&] { one = build_line_spaces(tree, atlas, 10); });
        tbb::task_arena(2).execute([&] { two = build_line_spaces(tree, atlas, 10); });
        EXPECT_EQ(one.slot_of_node, two.slot_of_node) << what;
        EXPECT_EQ(one.bits, two.bits) << what;
    });
    // And through the Accel: same memory and the same answers and counters.
    const NTreeCase& c = ntree_case("clusters");
    for (int share : kShares) {
        auto a = make_ntree_accel(4, 3, true, 1, share), b = make_ntree_accel(4, 3, true, 1, share);
        build_accel(*a, c.scene, BuildOptions{1, 0});
        build_accel(*b, c.scene, BuildOptions{2, 0});
        const MemoryReport ma = a->memory(), mb = b->memory();
        ASSERT_EQ(ma.parts, mb.parts) << a->spec();
        TraceCounters ca, cb;
        const Answers ra = trace_answers(*a, c.rays, &ca), rb = trace_answers(*b, c.rays, &cb);
        expect_bit_exact(ra, rb, c.rays, a->spec() + " built with 1 and 2 threads");
        EXPECT_EQ(ca.ls_lookups, cb.ls_lookups) << a->spec();
        EXPECT_EQ(ca.ls_skips, cb.ls_skips) << a->spec();
        EXPECT_EQ(ca.node_visits, cb.node_visits) << a->spec();
    }
}

TEST(LineSpaceShare, ATinyShareStoresNothingAndTracesAsThePlainNTree) {
    const NTreeCase& c = ntree_case("soup");
    auto brute = make_bruteforce_accel();
    brute->build(c.scene, {});
    const Answers ref = trace_answers(*brute, c.rays);
    auto accel = make_ntree_accel(7, 2, true, kDefaultMaxLeafPrims, 1);
    accel->build(c.scene, {});
    const MemoryReport m = accel->memory();
    ASSERT_EQ(part(m, "line-space bits"), 0u) << "1 % of this tree should not fit one N = 7 line space";
    EXPECT_EQ(part(m, "line-space index"), 0u);
    TraceCounters counters;
    expect_bit_exact(ref, trace_answers(*accel, c.rays, &counters), c.rays, accel->spec());
    EXPECT_EQ(counters.ls_lookups, 0u);
    EXPECT_EQ(counters.ls_skips, 0u);
    auto plain = make_ntree_accel(7, 2, false);
    plain->build(c.scene, {});
    TraceCounters plain_counters;
    trace_answers(*plain, c.rays, &plain_counters);
    EXPECT_EQ(counters.node_visits, plain_counters.node_visits);
    EXPECT_EQ(counters.prim_tests, plain_counters.prim_tests);
}

TEST(LineSpaceShare, AModerateShareStillSkipsWhereTheSceneLeavesSpace) {
    const NTreeCase& c = ntree_case("clusters");
    // Trees large enough for a quarter to hold some line spaces (one is 4.5 KB at N = 7).
    const struct {
        int n, d;
        std::uint32_t leaf;
    } configs[] = {{3, 2, kDefaultMaxLeafPrims}, {3, 3, kDefaultMaxLeafPrims}, {4, 2, kDefaultMaxLeafPrims},
                   {4, 3, kDefaultMaxLeafPrims}, {5, 3, 1},                    {7, 3, 1}};
    for (const auto [n, d, leaf] : configs) {
        auto accel = make_ntree_accel(n, d, true, leaf, kModerateShare);
        accel->build(c.scene, {});
        const MemoryReport m = accel->memory();
        EXPECT_LE(part(m, "line-space bits") + part(m, "line-space index"),
                  (part(m, "nodes") + part(m, "primitive ids") + part(m, "leaf blocks")) * kModerateShare / 100) << accel->spec();
        TraceCounters counters;
        trace_answers(*accel, c.rays, &counters);
        EXPECT_GT(counters.ls_lookups, 0u) << accel->spec();
        EXPECT_GT(counters.ls_skips, 0u) << accel->spec();
        auto plain = make_ntree_accel(n, d, false, leaf);
        plain->build(c.scene, {});
        TraceCounters plain_counters;
        trace_answers(*plain, c.rays, &plain_counters);
        EXPECT_LT(counters.node_visits, plain_counters.node_visits) << accel->spec();
    }
}

}  // namespace
}  // namespace lsb
