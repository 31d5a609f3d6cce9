#pragma once
/// Packet traversal of the N-tree (`ntree:...,packet=8`, `linespace:...,packet=8`): 8
/// consecutive rays of a chunk walk the tree together, slice by slice, as coherent grid
/// traversal does (Wald et al. 2006). At every inner node the packet steps along its major
/// axis; per slice each ray's footprint (the child cells its segment in the slice can touch)
/// is computed in lanes, their union is visited once for the packet, and a non-empty child is
/// handed to the rays whose footprint holds it: a leaf to each ray's own leaf loop
/// (core/leaf_loop.h), an inner child to the packet walk again with those rays. The answers
/// are bit for bit those of ntree_traversal.h (DESIGN.md, "Packet traversal").
///
/// A packet is walked together only when its rays are near (not far rays), share the sign of
/// the major direction and point within kPacketCone of each other; the other rays of the
/// chunk are traced one by one, and the counters say how many (packet_rays, alone_rays).
/// With line spaces, every ray entering a node asks its own shaft, as the single-ray walk
/// does (lookup=ray), or the packet computes all its rays' shafts in lanes and makes one lookup
/// where they are the same (lookup=packet); shared_shafts counts the node entries at which all
/// the packet's rays asked the same shaft.
///
/// The parts, each a header of ntree_packet.cpp: the lanes (ntree_packet_lanes.h), packet
/// formation (ntree_packet_form.h), the walk (ntree_packet_walk.h) and the line-space lookup
/// at node entry (ntree_packet_lookup.h).
#include <cstdint>
#include <span>
#include <string>

#include "core/accel.h"
#include "linespace/ntree_traversal.h"

namespace lsb {

inline constexpr int kNTreePacketWidth = 8;
/// `packet=64`: 64 consecutive rays (an 8 x 8 tile in the tile8 order) walk as one frustum, 8
/// packets of 8 lanes (ntree_tile_walk.h).
inline constexpr int kNTreeTileWidth = 64;
/// Cells of a node's face grid a packet's entry points may span for the packet to walk it
/// together; beyond, each ray walks that subtree on its own. 16: about where the union of the
/// footprints (16+ cells a slice) costs what the rays' own walks (about 2 cells a slice each)
/// do; 4 and 9 measured slower on every tree tried (DESIGN.md, "Packet traversal").
inline constexpr int kPacketSpread = 16;
/// Fewest rays of a packet that walk it together; fewer, and all walk alone.
inline constexpr int kPacketMinRays = 4;
/// Largest angle between a packet's rays that it walks together, as a cosine: about 18 degrees.
inline constexpr float kPacketCone = 0.95f;

/// What accel_settings records of a packet structure: the width (8 or 64) and the cone.
inline std::string ntree_packet_settings(int width = kNTreePacketWidth) {
    return "packet_width=" + std::to_string(width) + ",packet_cone=" + std::to_string(kPacketCone).substr(0, 4);
}

/// How a packet asks a node's line space (`lookup=ray|packet|tile`): each ray its own shaft in
/// turn, or all the rays' shafts at once in lanes and one lookup where they are one shaft; or
/// (packet=64) first one test for the whole tile, the shafts of the rectangles of patches its
/// frustum crosses, then `packet`'s lookups where a shaft of them is not empty. All make the
/// same skips; the counters say how many lookups each made.
enum class PacketLookup { kRay, kPacket, kTile };
inline const char* const kPacketLookupNames[] = {"ray", "packet", "tile"};
/// lookup=tile: the most shafts one tile test reads; a larger rectangle, and the packets look up.
inline constexpr int kTileShafts = 64;

/// Closest hit per ray, packets of `width` consecutive rays: kNTreePacketWidth, or
/// kNTreeTileWidth (tiles of 8 packets walked as one frustum where their packets agree on the
/// major axis and sign, the others as packets). view.table, view.expansion and
/// view.approx_depth are not supported (std::logic_error).
void ntree_packet_intersect(const NTreeView& view, std::span<const Ray> rays, std::span<Hit> hits,
                            TraceCounters* counters, PacketLookup lookup = PacketLookup::kRay,
                            int width = kNTreePacketWidth);
/// Any hit per ray in [tnear, tfar], packets of `width` consecutive rays.
void ntree_packet_occluded(const NTreeView& view, std::span<const Ray> rays, std::span<std::uint8_t> occluded,
                           TraceCounters* counters, PacketLookup lookup = PacketLookup::kRay,
                           int width = kNTreePacketWidth);

}  // namespace lsb
