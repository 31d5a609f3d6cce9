#include "harness/verify_batch.h"

#include <fmt/format.h>

#include "core/cache_sim.h"
#include "core/error.h"

namespace lsb {
namespace {

constexpr int kReportedMismatches = 3;  ///< per structure and batch, on stderr

}  // namespace

Tally compare_closest_batch(const Scene& scene, const ExactnessRule& rule, const RayBatch& batch,
                            const std::vector<Hit>& ours, const std::vector<Hit>& ref, const std::string& who) {
    Tally tally;
    for (std::size_t i = 0; i < batch.rays.size(); ++i) {
        const Verdict v = compare_closest(scene, rule, batch.rays[i], ours[i], ref[i]);
        if (v == Verdict::tie) ++tally.ties;
        if (v != Verdict::mismatch) continue;
        if (++tally.mismatches <= kReportedMismatches)
            fmt::print(stderr, "  mismatch {} {} ray {}: prim {} t {:.9g}, embree prim {} t {:.9g}\n", who,
                       batch_name(batch.kind), i, ours[i].found() ? std::int64_t(ours[i].prim) : -1, ours[i].t,
                       ref[i].found() ? std::int64_t(ref[i].prim) : -1, ref[i].t);
    }
    return tally;
}

Tally compare_occluded_batch(const Scene& scene, const ExactnessRule& rule, const RayBatch& batch,
                             const std::vector<std::uint8_t>& ours, const std::vector<std::uint8_t>& ref,
                             const std::function<Hit(std::size_t)>& our_occluder, const Accel& reference,
                             const std::string& who) {
    Tally tally;
    for (std::size_t i = 0; i < batch.rays.size(); ++i) {
        if (ours[i] == ref[i]) continue;
        Hit occluder;
        if (ours[i]) occluder = our_occluder(i);
        else reference.intersect(std::span(&batch.rays[i], 1), std::span(&occluder, 1), nullptr);
        const Verdict v = compare_occluded(scene, rule, batch.rays[i], ours[i] != 0, ref[i] != 0, occluder);
        if (v == Verdict::tie) ++tally.ties;
        if (v != Verdict::mismatch) continue;
        if (++tally.mismatches <= kReportedMismatches)
            fmt::print(stderr, "  mismatch {} {} ray {}: occluded {}, embree {}\n", who, batch_name(batch.kind), i,
                       int(ours[i]), int(ref[i]));
    }
    return tally;
}

ReferenceAnswers trace_reference(const Accel& reference, const RayBatch& batch, const TraceableRays& rays,
                                 int threads) {
    ReferenceAnswers answers;
    if (is_any_hit(batch.kind)) trace_occluded(reference, rays, threads, answers.occluded, nullptr, coherence_of(batch.kind));
    else trace_closest(reference, rays, threads, answers.hits, nullptr, coherence_of(batch.kind));
    return answers;
}

std::string tally_text(const Tally& t, std::size_t rays) {
    if (!t.approximate) return fmt::format("{} mismatches, {} ties", t.mismatches, t.ties);
    const double n = rays ? double(rays) : 1.0;
    return fmt::format("approximate: {} false occlusions ({:.2f} %), {} false visibilities ({:.2f} %)",
                       t.false_occlusions, 100.0 * double(t.false_occlusions) / n, t.false_visibilities,
                       100.0 * double(t.false_visibilities) / n);
}

void set_tally(ResultRow& row, const Tally& t) {
    if (t.approximate) {
        row.false_occlusions = t.false_occlusions;
        row.false_visibilities = t.false_visibilities;
        row.mismatches.reset();
        row.ties.reset();
        row.status = "ok";
        return;
    }
    row.mismatches = t.mismatches;
    row.ties = t.ties;
    row.status = t.mismatches ? "mismatch" : "ok";
}

void check_answerable(const Accel& accel, const std::string& who, BatchKind kind) {
    if (accel.approximate() && !is_any_hit(kind))
        throw InputError(fmt::format("{} answers any-hit batches (shadow, ao) only, approximately; {} is a closest-hit "
                                     "batch: leave it out (--batch shadow, --batch ao)",
                                     who, batch_name(kind)));
}

Tally verify_batch(const Scene& scene, const ExactnessRule& rule, const RayBatch& batch, const TraceableRays& rays,
                   const Accel& accel, const Accel& reference, const ReferenceAnswers& answers, int threads,
                   TraceCounters& counters, const std::string& who, CacheState cache) {
    check_answerable(accel, who, batch.kind);
    // The verifying trace is the counting pass's warm-up (trace.h, count_trace); a second
    // trace counts, so that verified rows count what 'bench' rows count.
    begin_counting_pass();
    TraceCounters warm_up;
    const auto counted = [&] { counters += count_after_warm_up(accel, rays.rays, batch.kind, threads, cache); };
    if (accel.approximate()) {
        std::vector<std::uint8_t> occluded;
        trace_occluded(accel, rays, threads, occluded, &warm_up, coherence_of(batch.kind));
        counted();
        Tally tally;
        tally.approximate = true;
        for (std::size_t i = 0; i < occluded.size(); ++i) {
            tally.false_occlusions += occluded[i] && !answers.occluded[i];
            tally.false_visibilities += !occluded[i] && answers.occluded[i];
        }
        return tally;
    }
    if (is_any_hit(batch.kind)) {
        std::vector<std::uint8_t> occluded;
        trace_occluded(accel, rays, threads, occluded, &warm_up, coherence_of(batch.kind));
        counted();
        const auto our_occluder = [&](std::size_t i) {
            Hit occluder;
            accel.intersect(std::span(&batch.rays[i], 1), std::span(&occluder, 1), nullptr);
            return occluder;
        };
        return compare_occluded_batch(scene, rule, batch, occluded, answers.occluded, our_occluder, reference, who);
    }
    std::vector<Hit> hits;
    trace_closest(accel, rays, threads, hits, &warm_up, coherence_of(batch.kind));
    counted();
    return compare_closest_batch(scene, rule, batch, hits, answers.hits, who);
}

}  // namespace lsb
