/// The packet traversal (ntree_packet.h): a chunk's groups of 8 rays formed into packets
/// (ntree_packet_form.h), each packet's walk (ntree_packet_walk.h, which asks the line spaces
/// through ntree_packet_lookup.h), then the single-ray walk for the rays no packet took.
#include "linespace/ntree_packet.h"

#include <algorithm>
#include <bit>
#include <new>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "core/leaf_loop.h"
#include "linespace/ntree_packet_form.h"
#include "linespace/ntree_packet_lanes.h"
#include "linespace/ntree_packet_walk.h"

namespace lsb {
namespace {

using namespace ntree_packet;

/// The rays of a chunk a packet could not take, traced one by one by the single-ray walk
/// after the packets: copied together so that one call traces them.
struct AloneRays {
    std::vector<Ray> rays;
    std::vector<std::uint32_t> index;
    void add(const Ray& r, std::uint32_t i) { rays.push_back(r), index.push_back(i); }
};

/// Traces the packet of rays[first, first + count) (count <= W) that `choice` names; the
/// group's other rays go into `alone`. `answer(l, leaves)` stores ray first + l's answer.
template <bool kLineSpace, bool kDense, class Leaves, class Answer>
void trace_packet(const NTreeView& view, PacketLookup lookup, const LeafData& leaf, std::span<const Ray> rays,
                  std::size_t first, int count, const Choice& choice, std::vector<PartTally>* tallies,
                  TraceCounters& sum, AloneRays& alone, Answer&& answer) {
    const Scene& scene = *view.scene;
    const Ray* r = rays.data() + first;
    const Mask lanes = choice.lanes;
    for (int l = 0; l < count; ++l)
        if (!((lanes >> l) & 1u)) alone.add(r[l], std::uint32_t(first) + std::uint32_t(l));
    if (!lanes) return;
    PacketRays packet;
    packet.major = choice.major;
    packet.sign = choice.sign;
    fill_packet(*view.tree, transpose(r, count), lanes, packet);
    // Raw storage, constructed lane by lane: an array of std::optional was cleared whole
    // (a memset of kilobytes per packet).
    static_assert(std::is_trivially_destructible_v<PreparedRay> && std::is_trivially_destructible_v<Leaves>);
    alignas(PreparedRay) unsigned char prepared[W][sizeof(PreparedRay)];
    alignas(Leaves) unsigned char storage[W][sizeof(Leaves)];
    Leaves* leaves[W] = {};
    for_lanes(lanes, [&](int l) {
        PartTally* tally = nullptr;
        if constexpr (Leaves::kCounting) tally = &(*tallies)[std::size_t(l)], tally->begin_ray();
        const PreparedRay* pr = new (prepared[l]) PreparedRay(scene, r[l]);
        leaves[l] = new (storage[l]) Leaves(scene, leaf, *pr, tally);
    });
    PacketWalk<kLineSpace, kDense, Leaves>(view, lookup, packet, r, leaves, sum).run(lanes);
    for_lanes(lanes, [&](int l) {
        if constexpr (Leaves::kCounting) sum.prim_tests += leaves[l]->prim_tests();
        answer(l, *leaves[l]);
    });
    if constexpr (Leaves::kCounting) ++sum.packets, sum.packet_rays += std::uint64_t(std::popcount(lanes));
}

/// Packets of W consecutive rays, then the single-ray walk for the rays no packet took (all
/// of them in place, with no copy, when no group formed a packet).
template <bool kLineSpace, bool kDense, class Leaves, class Answer, class Alone>
void trace_packets(const NTreeView& view, PacketLookup lookup, std::span<const Ray> rays, TraceCounters* counters,
                   Answer&& answer, Alone&& alone_walk) {
    const std::size_t groups = (rays.size() + W - 1) / W;
    std::vector<Choice> choices(groups);
    bool any = false;
    for (std::size_t g = 0; g < groups; ++g) {
        const std::size_t first = g * W;
        const int count = int(std::min<std::size_t>(W, rays.size() - first));
        Choice& c = choices[g];
        c.lanes = choose_lanes(*view.scene, *view.tree, transpose(rays.data() + first, count), count, c.major, c.sign);
        any = any || c.lanes != 0;
    }
    TraceCounters sum;
    if (!any) {
        alone_walk(nullptr, counters);
        if constexpr (Leaves::kCounting) sum.alone_rays += rays.size(), *counters += sum;
        return;
    }
    const LeafData leaf = view.tree->leaf_data();
    std::vector<std::uintptr_t> lines[W];
    std::vector<PartTally> tallies;
    if constexpr (Leaves::kCounting)
        for (auto& l : lines) tallies.emplace_back(*view.scene, l);
    AloneRays alone;
    alone.rays.reserve(rays.size());
    alone.index.reserve(rays.size());
    for (std::size_t g = 0; g < groups; ++g) {
        const std::size_t first = g * W;
        const int count = int(std::min<std::size_t>(W, rays.size() - first));
        trace_packet<kLineSpace, kDense, Leaves>(view, lookup, leaf, rays, first, count, choices[g], &tallies, sum,
                                                 alone, [&](int l, const Leaves& lv) { answer(first + std::size_t(l), lv); });
    }
    if (!alone.rays.empty()) alone_walk(&alone, counters);
    if constexpr (Leaves::kCounting) sum.alone_rays += alone.rays.size(), *counters += sum;
}

template <bool kLineSpace, template <bool> class Leaves, class Trace>
void with_layout(const NTreeView& view, TraceCounters* counters, Trace&& trace) {
    const bool dense = view.tree->dense;
    if (counters) dense ? trace.template operator()<kLineSpace, true, Leaves<true>>()
                        : trace.template operator()<kLineSpace, false, Leaves<true>>();
    else dense ? trace.template operator()<kLineSpace, true, Leaves<false>>()
               : trace.template operator()<kLineSpace, false, Leaves<false>>();
}

/// Runs `trace<kLineSpace, kDense, Leaves>()` with the kernel of the view.
template <template <bool> class Leaves, class Trace>
void with_kernel(const NTreeView& view, TraceCounters* counters, Trace&& trace) {
    if (view.table || view.expansion || view.approx_depth > 0)
        throw std::logic_error("packet traversal: the shaft table, cell expansion and approx are not supported");
    if (view.line_spaces) with_layout<true, Leaves>(view, counters, trace);
    else with_layout<false, Leaves>(view, counters, trace);
}

}  // namespace

void ntree_packet_intersect(const NTreeView& view, std::span<const Ray> rays, std::span<Hit> hits,
                            TraceCounters* counters, PacketLookup lookup) {
    with_kernel<ClosestHitLeaves>(view, counters, [&]<bool kLineSpace, bool kDense, class Leaves>() {
        trace_packets<kLineSpace, kDense, Leaves>(
            view, lookup, rays, counters, [&](std::size_t i, const Leaves& lv) { hits[i] = lv.hit(); },
            [&](const AloneRays* alone, TraceCounters* c) {
                if (!alone) return ntree_intersect(view, rays, hits, c);
                std::vector<Hit> out(alone->rays.size());
                ntree_intersect(view, alone->rays, out, c);
                for (std::size_t j = 0; j < out.size(); ++j) hits[alone->index[j]] = out[j];
            });
    });
}

void ntree_packet_occluded(const NTreeView& view, std::span<const Ray> rays, std::span<std::uint8_t> occluded,
                           TraceCounters* counters, PacketLookup lookup) {
    with_kernel<AnyHitLeaves>(view, counters, [&]<bool kLineSpace, bool kDense, class Leaves>() {
        trace_packets<kLineSpace, kDense, Leaves>(
            view, lookup, rays, counters, [&](std::size_t i, const Leaves& lv) { occluded[i] = lv.occluded() ? 1 : 0; },
            [&](const AloneRays* alone, TraceCounters* c) {
                if (!alone) return ntree_occluded(view, rays, occluded, c);
                std::vector<std::uint8_t> out(alone->rays.size());
                ntree_occluded(view, alone->rays, out, c);
                for (std::size_t j = 0; j < out.size(); ++j) occluded[alone->index[j]] = out[j];
            });
    });
}

}  // namespace lsb
