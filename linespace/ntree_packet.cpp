/// The packet traversal (ntree_packet.h): a chunk's groups of 8 rays formed into packets
/// (ntree_packet_form.h), each packet's walk (ntree_packet_walk.h, which asks the line spaces
/// through ntree_packet_lookup.h) or, with packet=64, 8 packets' walk as one tile
/// (ntree_tile_walk.h), then the single-ray walk for the rays no packet took.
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
#include "linespace/ntree_tile_walk.h"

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

/// The groups of a tile (`groups` groups of W from `r`) that walk as one: those whose packet
/// has the major axis and sign most of them have and whose first walked ray points within
/// kPacketCone of the leading group's; none unless 2 or more do.
std::uint32_t tile_groups(const Ray* r, const Choice* choices, int groups) {
    const auto key = [&](int g) { return 2 * choices[g].major + (choices[g].sign > 0); };
    int votes[6] = {};
    for (int g = 0; g < groups; ++g)
        if (choices[g].lanes) ++votes[key(g)];
    const int best = int(std::max_element(votes, votes + 6) - votes);
    if (votes[best] < 2) return 0;
    const auto dir = [&](int g) { return r[g * W + std::countr_zero(choices[g].lanes)].dir; };
    int lead = 0;
    while (!choices[lead].lanes || key(lead) != best) ++lead;
    const Vec3 e = dir(lead);
    std::uint32_t out = 0;
    for (int g = lead; g < groups; ++g) {
        if (!choices[g].lanes || key(g) != best) continue;
        const Vec3 d = dir(g);
        const float de = dot(d, e);
        if (de > 0.0f && de * de >= kPacketCone * kPacketCone * dot(d, d) * dot(e, e)) out |= 1u << g;
    }
    return std::popcount(out) >= 2 ? out : 0;
}

/// Traces the tile of the groups `joined` of rays[first, first + count) (count <=
/// kNTreeTileWidth) as one frustum: their packets' rays; the groups' other rays go into
/// `alone`. `answer(i, leaves)` stores ray first + i's answer.
template <bool kLineSpace, bool kDense, class Leaves, class Answer>
void trace_tile(const NTreeView& view, PacketLookup lookup, const LeafData& leaf, std::span<const Ray> rays,
                std::size_t first, int count, const Choice* choices, std::uint32_t joined,
                std::vector<PartTally>* tallies, TraceCounters& sum, AloneRays& alone, Answer&& answer) {
    const Scene& scene = *view.scene;
    const NTree& tree = *view.tree;
    const Ray* r = rays.data() + first;
    TileRays tile;
    const Choice& lead = choices[std::countr_zero(joined)];
    tile.major = lead.major, tile.sign = lead.sign;
    TileMask lanes = 0;
    for (int g = 0; g * W < count; ++g) {
        if (!((joined >> g) & 1u)) continue;  // walked as its own packet
        const int in_group = std::min(W, count - g * W);
        const Mask walked = choices[g].lanes;
        for (int l = 0; l < in_group; ++l)
            if (!((walked >> l) & 1u)) alone.add(r[g * W + l], std::uint32_t(first) + std::uint32_t(g * W + l));
        tile.group[g].major = tile.major, tile.group[g].sign = tile.sign;
        fill_packet(tree, transpose(r + g * W, in_group), walked, tile.group[g]);
        lanes |= TileMask(walked) << (W * g);
    }
    static_assert(std::is_trivially_destructible_v<PreparedRay> && std::is_trivially_destructible_v<Leaves>);
    alignas(PreparedRay) unsigned char prepared[kNTreeTileWidth][sizeof(PreparedRay)];
    alignas(Leaves) unsigned char storage[kNTreeTileWidth][sizeof(Leaves)];
    Leaves* leaves[kNTreeTileWidth] = {};
    for (TileMask m = lanes; m; m &= m - 1) {
        const int i = std::countr_zero(m);
        PartTally* tally = nullptr;
        if constexpr (Leaves::kCounting) tally = &(*tallies)[std::size_t(i)], tally->begin_ray();
        const PreparedRay* pr = new (prepared[i]) PreparedRay(scene, r[i]);
        leaves[i] = new (storage[i]) Leaves(scene, leaf, *pr, tally);
    }
    TileWalk<kLineSpace, kDense, Leaves>(view, lookup, tile, r, leaves, sum).run(lanes);
    for (TileMask m = lanes; m; m &= m - 1) {
        const int i = std::countr_zero(m);
        if constexpr (Leaves::kCounting) sum.prim_tests += leaves[i]->prim_tests();
        answer(i, *leaves[i]);
    }
    if constexpr (Leaves::kCounting) ++sum.packets, sum.packet_rays += std::uint64_t(std::popcount(lanes));
}

/// Packets of W consecutive rays (with width 64, tiles of 8 such packets where 2 or more agree:
/// tile_groups), then the single-ray walk for the rays no packet took (all of them in place,
/// with no copy, when no group formed a packet).
template <bool kLineSpace, bool kDense, class Leaves, class Answer, class Alone>
void trace_packets(const NTreeView& view, PacketLookup lookup, int width, std::span<const Ray> rays,
                   TraceCounters* counters, Answer&& answer, Alone&& alone_walk) {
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
    std::vector<std::uintptr_t> lines[kNTreeTileWidth];
    std::vector<PartTally> tallies;
    if constexpr (Leaves::kCounting)
        for (auto& l : lines) tallies.emplace_back(*view.scene, l);
    AloneRays alone;
    alone.rays.reserve(rays.size());
    alone.index.reserve(rays.size());
    const std::size_t tile_groups_n = width == kNTreeTileWidth ? std::size_t(kTileGroups) : 1;
    for (std::size_t t = 0; t < groups; t += tile_groups_n) {
        const int in_tile = int(std::min(tile_groups_n, groups - t));
        const std::uint32_t joined = in_tile > 1 ? tile_groups(rays.data() + t * W, &choices[t], in_tile) : 0;
        if (joined) {
            const std::size_t first = t * W;
            const int count = int(std::min<std::size_t>(kNTreeTileWidth, rays.size() - first));
            const auto tile_answer = [&](int i, const Leaves& lv) { answer(first + std::size_t(i), lv); };
            trace_tile<kLineSpace, kDense, Leaves>(view, lookup, leaf, rays, first, count, &choices[t], joined,
                                                   &tallies, sum, alone, tile_answer);
        }
        for (std::size_t g = t; g < t + std::size_t(in_tile); ++g) {
            if ((joined >> (g - t)) & 1u) continue;
            const std::size_t first = g * W;
            const int count = int(std::min<std::size_t>(W, rays.size() - first));
            const auto packet_answer = [&](int l, const Leaves& lv) { answer(first + std::size_t(l), lv); };
            trace_packet<kLineSpace, kDense, Leaves>(view, lookup, leaf, rays, first, count, choices[g], &tallies, sum,
                                                     alone, packet_answer);
        }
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
                            TraceCounters* counters, PacketLookup lookup, int width) {
    with_kernel<ClosestHitLeaves>(view, counters, [&]<bool kLineSpace, bool kDense, class Leaves>() {
        trace_packets<kLineSpace, kDense, Leaves>(
            view, lookup, width, rays, counters, [&](std::size_t i, const Leaves& lv) { hits[i] = lv.hit(); },
            [&](const AloneRays* alone, TraceCounters* c) {
                if (!alone) return ntree_intersect(view, rays, hits, c);
                std::vector<Hit> out(alone->rays.size());
                ntree_intersect(view, alone->rays, out, c);
                for (std::size_t j = 0; j < out.size(); ++j) hits[alone->index[j]] = out[j];
            });
    });
}

void ntree_packet_occluded(const NTreeView& view, std::span<const Ray> rays, std::span<std::uint8_t> occluded,
                           TraceCounters* counters, PacketLookup lookup, int width) {
    with_kernel<AnyHitLeaves>(view, counters, [&]<bool kLineSpace, bool kDense, class Leaves>() {
        trace_packets<kLineSpace, kDense, Leaves>(
            view, lookup, width, rays, counters,
            [&](std::size_t i, const Leaves& lv) { occluded[i] = lv.occluded() ? 1 : 0; },
            [&](const AloneRays* alone, TraceCounters* c) {
                if (!alone) return ntree_occluded(view, rays, occluded, c);
                std::vector<std::uint8_t> out(alone->rays.size());
                ntree_occluded(view, alone->rays, out, c);
                for (std::size_t j = 0; j < out.size(); ++j) occluded[alone->index[j]] = out[j];
            });
    });
}

}  // namespace lsb
