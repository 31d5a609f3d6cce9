// linespace/expansion_jump.h: the jump's AVX2 count of crossings against its scalar
// reference, on crossings of both directions, parallel axes, every extent and exits on a crossing.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "linespace/expansion_jump.h"
#include "tests/support/ntree_cases.h"

namespace lsb {
namespace {

using namespace lsb::testing;

TEST(CellExpansion, CountsCrossingsWithAVX2AsTheScalarLoopDoes) {
    // The jump's AVX2 count against the scalar reference, on crossings of both directions,
    // parallel axes (t_base = inf, t_delta = 0), every extent, and exits on a crossing (ties).
    Rng rng(21);
    const float inf = std::numeric_limits<float>::infinity();
    int checked = 0, ties_met = 0;
    for (int i = 0; i < 200000; ++i) {
        const int step = int(rng() % 3) - 1, ext = int(rng() % 16), far0 = int(rng() % 17);
        const float scale = std::ldexp(1.0f, int(rng() % 40) - 20);
        const float base = step == 0 ? inf : uniform(rng, -4.0f, 4.0f) * scale;
        const float delta = step == 0 ? 0.0f : float(step) * uniform(rng, 1e-3f, 2.0f) * scale;
        // An exit on one of the crossings (a tie), or between them.
        const int k = int(rng() % 17);
        float t_exit = base + float(far0 + k * step) * delta;
        if (step == 0 || rng() % 2) t_exit = uniform(rng, -4.0f, 40.0f) * scale;
        const bool ties = rng() % 2;
        const int want = crossings_before_scalar(base, delta, far0, step, ext, t_exit, ties);
        ASSERT_EQ(crossings_before(base, delta, far0, step, ext, t_exit, ties), want)
            << "base " << base << " delta " << delta << " far0 " << far0 << " step " << step << " ext " << ext
            << " t_exit " << t_exit << " ties " << ties;
        ++checked;
        ties_met += ties && want > 0 && t_exit == base + float(far0 + (want - 1) * step) * delta;
    }
    EXPECT_GT(ties_met, 1000) << "the exits on a crossing were not met: the test tests less than it says";
    EXPECT_EQ(checked, 200000);
}

}  // namespace
}  // namespace lsb
