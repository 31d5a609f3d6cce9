#pragma once
// Per ray, bit for bit (HARNESS.md, "Exactness"): in-house structures and brute force must
// return the same primitive, the same float t (bit pattern) and the same occluded flag.
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "core/accel.h"
#include "core/scene.h"

namespace lsb::testing {

/// One structure's answers on a set of rays: closest hits and any-hit flags.
struct Answers {
    std::vector<Hit> hits;
    std::vector<std::uint8_t> occluded;
};

/// Closest and any hit of every ray through the structure's own batch calls (no trace loop),
/// summing into `counters` when given.
Answers trace_answers(const Accel& accel, std::span<const Ray> rays, TraceCounters* counters = nullptr);

bool same_bits(float a, float b);
int hit_count(const Answers& answers);
/// "org (x, y, z) dir (x, y, z) [tnear, tfar]" at full float precision, for failure messages.
std::string describe(const Ray& ray);

/// Fails the test for each ray where `got` differs from `want` in primitive, t bits or
/// occluded flag (the first 10 one by one, then a count); returns how many differ.
int expect_bit_exact(const Answers& want, const Answers& got, std::span<const Ray> rays, const std::string& label);

/// `accel` (built over `scene`) against brute force, bit for bit, traced without and with
/// counters (counting never changes an answer); the counters must count something when the
/// scene has primitives. Returns how many rays hit (so a test can check it tested something).
int expect_matches_bruteforce(const Accel& accel, const Scene& scene, std::span<const Ray> rays,
                              const std::string& label);
/// A traversal's own entry points (closest and any hit over a span of rays, counters optional),
/// without the Accel around them, against brute force over `scene`: bit for bit, traced without
/// and with counters, which count node visits only when given. Returns how many rays hit.
using IntersectCall = std::function<void(std::span<const Ray>, std::span<Hit>, TraceCounters*)>;
using OccludedCall = std::function<void(std::span<const Ray>, std::span<std::uint8_t>, TraceCounters*)>;
int expect_entry_points_match_bruteforce(const Scene& scene, std::span<const Ray> rays, const IntersectCall& intersect,
                                         const OccludedCall& occluded, const std::string& label);
/// Builds `accel` over `scene` and runs expect_matches_bruteforce.
int build_and_compare(Accel& accel, const Scene& scene, std::span<const Ray> rays);

}  // namespace lsb::testing
