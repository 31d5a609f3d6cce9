#include "tests/support/bit_exact.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <iomanip>
#include <sstream>

#include "baselines/bruteforce_accel.h"

namespace lsb::testing {

Answers trace_answers(const Accel& accel, std::span<const Ray> rays, TraceCounters* counters) {
    Answers out;
    out.hits.resize(rays.size());
    out.occluded.resize(rays.size());
    accel.intersect(rays, out.hits, counters);
    accel.occluded(rays, out.occluded, counters);
    return out;
}

bool same_bits(float a, float b) { return std::bit_cast<std::uint32_t>(a) == std::bit_cast<std::uint32_t>(b); }

int hit_count(const Answers& answers) {
    int n = 0;
    for (const Hit& h : answers.hits) n += h.found();
    return n;
}

std::string describe(const Ray& r) {
    std::ostringstream s;
    s << std::setprecision(9) << "org (" << r.org.x << ", " << r.org.y << ", " << r.org.z << ") dir (" << r.dir.x
      << ", " << r.dir.y << ", " << r.dir.z << ") [" << r.tnear << ", " << r.tfar << "]";
    return s.str();
}

int expect_bit_exact(const Answers& want, const Answers& got, std::span<const Ray> rays, const std::string& label) {
    EXPECT_EQ(got.hits.size(), rays.size()) << label;
    EXPECT_EQ(got.occluded.size(), rays.size()) << label;
    const std::size_t n = std::min({rays.size(), want.hits.size(), got.hits.size(), want.occluded.size(),
                                    got.occluded.size()});
    int mismatches = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const Hit &w = want.hits[i], &g = got.hits[i];
        const bool same = g.prim == w.prim && same_bits(g.t, w.t) && got.occluded[i] == want.occluded[i];
        if (!same && ++mismatches <= 10)
            ADD_FAILURE() << std::setprecision(9) << label << ", ray " << i << " " << describe(rays[i]) << ": got prim "
                          << g.prim << " t " << g.t << " occluded " << int(got.occluded[i]) << ", reference prim "
                          << w.prim << " t " << w.t << " occluded " << int(want.occluded[i]);
    }
    EXPECT_EQ(mismatches, 0) << label << ": " << mismatches << " of " << n << " rays differ";
    return mismatches;
}

int expect_matches_bruteforce(const Accel& accel, const Scene& scene, std::span<const Ray> rays,
                              const std::string& label) {
    auto reference = make_bruteforce_accel();
    reference->build(scene, BuildOptions{});
    const Answers want = trace_answers(*reference, rays);
    const Answers got = trace_answers(accel, rays);
    TraceCounters counters;
    const Answers counted = trace_answers(accel, rays, &counters);
    expect_bit_exact(want, got, rays, label);
    expect_bit_exact(got, counted, rays, label + " (counting)");
    if (!rays.empty() && scene.prim_count() > 0) {
        EXPECT_GT(counters.node_visits, 0u) << label;
        EXPECT_GT(counters.prim_tests, 0u) << label;
    }
    return hit_count(want);
}

int expect_entry_points_match_bruteforce(const Scene& scene, std::span<const Ray> rays, const IntersectCall& intersect,
                                         const OccludedCall& occluded, const std::string& label) {
    auto reference = make_bruteforce_accel();
    reference->build(scene, BuildOptions{});
    const Answers want = trace_answers(*reference, rays);
    for (bool counting : {false, true}) {
        TraceCounters counters;
        Answers got{std::vector<Hit>(rays.size()), std::vector<std::uint8_t>(rays.size(), 9)};
        intersect(rays, got.hits, counting ? &counters : nullptr);
        occluded(rays, got.occluded, counting ? &counters : nullptr);
        expect_bit_exact(want, got, rays, label + (counting ? " (counting)" : ""));
        EXPECT_EQ(counters.node_visits > 0, counting) << label;
    }
    return hit_count(want);
}

int build_and_compare(Accel& accel, const Scene& scene, std::span<const Ray> rays) {
    accel.build(scene, BuildOptions{});
    return expect_matches_bruteforce(accel, scene, rays, accel.spec() + " on " + scene.name);
}

}  // namespace lsb::testing
