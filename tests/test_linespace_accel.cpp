// linespace/linespace_accel.h, the Accel of `ntree` and `linespace`: its spec is the registry's
// canonical form, its memory report by part, its counter support, the configurations it refuses,
// and the memory budget it charges (the atlas and the share at the set-up peak).
#include <gtest/gtest.h>

#include <string>

#include "core/error.h"
#include "harness/registry.h"
#include "linespace/linespace_accel.h"
#include "linespace/mask_atlas.h"
#include "tests/support/ntree_cases.h"

namespace lsb {
namespace {

using namespace lsb::testing;

TEST(NTree, ReportsSpecCountersAndMemoryByPart) {
    // spec() is the registry's canonical form, so CSV rows of both name the same structure.
    for (const char* text : {"linespace:N=9,d=3", "linespace:share=10,N=9", "ntree:N=9,d=3", "ntree:leaf=4",
                             "linespace:mode=table", "linespace:M=3,mode=table,leaf=8", "linespace:leaf=16", "ntree:dense=1",
                             "linespace:dense=1,share=10"}) {
        const AccelSpec parsed = parse_accel_spec(text);
        EXPECT_EQ(make_accel(parsed)->spec(), parsed.canonical()) << text;
    }
    auto spec = parse_accel_spec("linespace:N=9,d=3");
    auto accel = make_accel(spec);
    EXPECT_EQ(accel->spec(), "linespace:N=9,d=3");
    EXPECT_EQ(make_ntree_accel(9, 3, true, kDefaultMaxLeafPrims, 10)->spec(), "linespace:N=9,d=3,share=10");
    EXPECT_EQ(make_ntree_accel(9, 3, false)->spec(), "ntree:N=9,d=3");
    const Scene& scene = ntree_case("soup").scene;
    accel->build(scene, {});
    // The atlas is set-up data: freed once the line spaces are built, not reported.
    const MemoryReport m = accel->memory();
    ASSERT_EQ(m.parts.size(), 5u);
    EXPECT_EQ(m.parts[0].first, "nodes");
    EXPECT_EQ(m.parts[1].first, "primitive ids");
    EXPECT_EQ(m.parts[2].first, "leaf blocks");
    EXPECT_EQ(m.parts[3].first, "line-space bits");
    EXPECT_EQ(m.parts[4].first, "line-space index");
    for (const auto& p : m.parts) EXPECT_GT(p.second, 0u) << p.first;
    const CounterSupport cs = accel->counter_support();
    EXPECT_TRUE(cs.node_visits && cs.prim_tests && cs.linespace);
    EXPECT_FALSE(make_ntree_accel(4, 2, false)->counter_support().linespace);
    EXPECT_THROW(make_ntree_accel(1, 2, false), std::invalid_argument);
    EXPECT_THROW(make_ntree_accel(17, 2, true), std::invalid_argument);
    EXPECT_THROW(make_ntree_accel(4, 9, true), std::invalid_argument);
    EXPECT_THROW(make_ntree_accel(4, 2, true, kDefaultMaxLeafPrims, 1001), std::invalid_argument);
    EXPECT_THROW(make_ntree_accel(4, 2, true, kDefaultMaxLeafPrims, -1), std::invalid_argument);
    EXPECT_THROW(make_ntree_accel(4, 2, false, kDefaultMaxLeafPrims, 10), std::invalid_argument);  // no line space to share
}

TEST(NTree, MemoryBudgetRefusesWithTheEstimate) {
    const Scene& scene = ntree_case("soup").scene;
    BuildOptions options;
    options.memory_budget_bytes = 100000;  // below the N = 8 mask atlas alone (3.9 MB)
    auto ls = make_ntree_accel(8, 3, true);
    try {
        ls->build(scene, options);
        FAIL() << "built over the budget";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("needs at least"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("budget"), std::string::npos) << e.what();
    }
    // The tree alone: refused while growing, with the same kind of message.
    options.memory_budget_bytes = 20000;
    EXPECT_THROW(make_ntree_accel(4, 3, false, 1)->build(scene, options), InputError);
    // Within a generous budget both build.
    options.memory_budget_bytes = 1ull << 30;
    EXPECT_NO_THROW(make_ntree_accel(4, 3, false)->build(scene, options));
    EXPECT_NO_THROW(make_ntree_accel(4, 3, true)->build(scene, options));
    EXPECT_NO_THROW(make_ntree_accel(4, 3, true, kDefaultMaxLeafPrims, 10)->build(scene, options));
}

TEST(NTree, MemoryBudgetChargesTheAtlasAndTheShareAtTheSetUpPeak) {
    const Scene& scene = ntree_case("soup").scene;
    BuildOptions options;
    options.memory_budget_bytes = 100000;  // below the N = 8 atlas, which is held while the share is built
    EXPECT_THROW(make_ntree_accel(8, 3, true, kDefaultMaxLeafPrims, 10)->build(scene, options), InputError);
    // Room for the tree and the atlas but not for the line spaces of a 1000 % share.
    auto plain = make_ntree_accel(4, 3, false, 1);
    plain->build(scene, {});
    options.memory_budget_bytes = plain->memory().total() + MaskAtlas::bytes_for(4) + 1000;
    try {
        make_ntree_accel(4, 3, true, 1, 1000)->build(scene, options);
        FAIL() << "built over the budget";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("line spaces"), std::string::npos) << e.what();
    }
    options.memory_budget_bytes += 1ull << 24;
    EXPECT_NO_THROW(make_ntree_accel(4, 3, true, 1, 1000)->build(scene, options));
}

}  // namespace
}  // namespace lsb
