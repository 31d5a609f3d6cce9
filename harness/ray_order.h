#pragma once
/// The order a batch's rays are traced in, as an experiment ('lsbench bench --order', a sweep
/// plan's `order`): as recorded (primary rays scanline by scanline, the rays that follow them in
/// the same pixel order), sorted so that neighbours in the trace run in the same direction
/// octant and start near each other, or tile8: by 8x8 pixel tiles, Morton order inside a tile,
/// the rays that follow a pixel in its place (HARNESS.md, "Ray order"). Answers do not depend on
/// it: TraceableRays::index keeps each ray's batch position, and trace_closest/trace_occluded
/// scatter by it.
#include <cstdint>
#include <string>
#include <vector>

#include "core/aabb.h"
#include "harness/trace.h"
#include "rays/batch_file.h"

namespace lsb {

enum class RayOrder { recorded, sorted, tile8 };

/// "recorded", "sorted" or "tile8"; throws InputError naming them for anything else.
RayOrder parse_ray_order(const std::string& name);
std::string ray_order_name(RayOrder order);

/// The 30-bit Morton code (10 bits per axis, x in the lowest bit) of p's cell in a 1024^3 grid
/// over `bounds`; a point outside is clamped to the nearest cell, a flat axis is cell 0.
std::uint32_t morton_code(Vec3 p, const Aabb& bounds);

/// The sort key of a ray: its direction octant (bit a set when the direction along axis a is
/// negative) above the Morton code of its origin.
std::uint64_t ray_order_key(const Ray& ray, const Aabb& bounds);

/// `rays` sorted by ray_order_key, stable (equal keys keep their recorded order), each ray
/// with its batch index.
TraceableRays sorted_by_octant_and_origin(const TraceableRays& rays, const Aabb& bounds);

/// Pixels per side of a tile of the tiled order: 2^kTileBits.
inline constexpr std::uint32_t kTileBits = 3;
inline constexpr std::uint32_t kTileSide = 1u << kTileBits;
/// The tiled order's key of a ray from `p` in an image of `resolution`^2 pixels: its path segment
/// (a batch's shadow rays of primary hits before those of deeper hits), then its tile, row by
/// row of tiles, then the Morton code of the pixel inside the tile (x in the lowest bit).
std::uint64_t tile8_key(RayPixel p, std::uint32_t resolution);

/// `rays` sorted by the tile8_key of their pixels (pixels[index], one per ray of the batch),
/// stable: a pixel's rays keep their recorded order. Throws InputError for a resolution of 0.
TraceableRays tiled_by_pixel(const TraceableRays& rays, const std::vector<RayPixel>& pixels, std::uint32_t resolution);

}  // namespace lsb
