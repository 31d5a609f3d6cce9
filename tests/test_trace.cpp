// harness/trace.h: the shared trace loop gives the same answers and counters on one thread and two.
#include <gtest/gtest.h>

#include <vector>

#include "baselines/bruteforce_accel.h"
#include "harness/trace.h"
#include "tests/support/test_scenes.h"

namespace lsb {
namespace {

using namespace lsb::testing;

TEST(TraceLoop, SameAnswersForOneAndTwoThreads) {
    Scene s = triangle_soup(3, 300, 0.08f, kUnitCube);
    append(s, random_spheres(4, 50, 0.05f, kUnitCube));
    s.finalize();
    auto bf = make_bruteforce_accel();
    bf->build(s, {});
    const auto rays = select_traceable(random_rays(6, 3000));
    std::vector<Hit> one, two;
    TraceCounters c1, c2;
    trace_closest(*bf, rays, 1, one, &c1);
    trace_closest(*bf, rays, 2, two, &c2);
    for (std::size_t i = 0; i < one.size(); ++i) {
        EXPECT_EQ(one[i].prim, two[i].prim);
        EXPECT_EQ(one[i].t, two[i].t);
    }
    EXPECT_EQ(c1.prim_tests, c2.prim_tests);
}

}  // namespace
}  // namespace lsb
