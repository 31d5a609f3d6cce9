#include "harness/ray_order.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/error.h"

namespace lsb {
namespace {

constexpr int kMortonBitsPerAxis = 10;
constexpr std::uint32_t kMortonCells = 1u << kMortonBitsPerAxis;

/// The cell of coordinate v over [lo, hi] in kMortonCells cells, clamped.
std::uint32_t cell_of(float v, float lo, float hi) {
    if (!(hi > lo)) return 0;
    const double f = (double(v) - double(lo)) / (double(hi) - double(lo)) * double(kMortonCells);
    return std::uint32_t(std::clamp(std::floor(f), 0.0, double(kMortonCells - 1)));
}

/// The 10 bits of x spread to every third bit.
std::uint32_t spread_bits(std::uint32_t x) {
    x &= 0x3ff;
    x = (x | (x << 16)) & 0x030000ff;
    x = (x | (x << 8)) & 0x0300f00f;
    x = (x | (x << 4)) & 0x030c30c3;
    x = (x | (x << 2)) & 0x09249249;
    return x;
}

}  // namespace

RayOrder parse_ray_order(const std::string& name) {
    if (name == "recorded") return RayOrder::recorded;
    if (name == "sorted") return RayOrder::sorted;
    if (name == "tile8") return RayOrder::tile8;
    throw InputError(fmt::format("--order '{}' is not accepted (accepted: recorded, sorted, tile8)", name));
}

std::string ray_order_name(RayOrder order) {
    switch (order) {
    case RayOrder::sorted: return "sorted";
    case RayOrder::tile8: return "tile8";
    case RayOrder::recorded: break;
    }
    return "recorded";
}

std::uint32_t morton_code(Vec3 p, const Aabb& bounds) {
    if (bounds.is_empty()) return 0;
    std::uint32_t code = 0;
    for (int a = 0; a < 3; ++a) code |= spread_bits(cell_of(p[a], bounds.lo[a], bounds.hi[a])) << a;
    return code;
}

std::uint64_t ray_order_key(const Ray& ray, const Aabb& bounds) {
    std::uint64_t octant = 0;
    for (int a = 0; a < 3; ++a) octant |= std::uint64_t(ray.dir[a] < 0.0f) << a;
    return octant << (3 * kMortonBitsPerAxis) | morton_code(ray.org, bounds);
}

std::uint64_t tile8_key(RayPixel p, std::uint32_t resolution) {
    const std::uint32_t x = p.pixel % resolution, y = p.pixel / resolution;
    const std::uint32_t tiles_per_row = (resolution + kTileSide - 1) / kTileSide;
    const std::uint64_t tile = std::uint64_t(y / kTileSide) * tiles_per_row + x / kTileSide;
    std::uint32_t inside = 0;  // the 2-D Morton code of (x, y) in the tile: kTileBits each, interleaved
    for (std::uint32_t b = 0; b < kTileBits; ++b) inside |= ((x >> b) & 1u) << (2 * b) | ((y >> b) & 1u) << (2 * b + 1);
    return std::uint64_t(p.segment) << 48 | tile << (2 * kTileBits) | inside;
}

namespace {

/// `rays` in the stable order of `keys` (one per ray), each ray with its batch index.
TraceableRays sorted_by_keys(const TraceableRays& rays, const std::vector<std::uint64_t>& keys) {
    std::vector<std::uint32_t> order(keys.size());
    std::iota(order.begin(), order.end(), 0u);
    std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return keys[a] < keys[b]; });
    TraceableRays out;
    out.total = rays.total;
    out.rays.reserve(order.size());
    out.index.reserve(order.size());
    for (std::uint32_t i : order) {
        out.rays.push_back(rays.rays[i]);
        out.index.push_back(rays.index[i]);
    }
    return out;
}

}  // namespace

TraceableRays sorted_by_octant_and_origin(const TraceableRays& rays, const Aabb& bounds) {
    std::vector<std::uint64_t> keys(rays.rays.size());
    for (std::size_t i = 0; i < keys.size(); ++i) keys[i] = ray_order_key(rays.rays[i], bounds);
    return sorted_by_keys(rays, keys);
}

TraceableRays tiled_by_pixel(const TraceableRays& rays, const std::vector<RayPixel>& pixels, std::uint32_t resolution) {
    if (resolution == 0) throw InputError("--order tile8: the batch has no image resolution");
    std::vector<std::uint64_t> keys(rays.rays.size());
    for (std::size_t i = 0; i < keys.size(); ++i) keys[i] = tile8_key(pixels.at(rays.index[i]), resolution);
    return sorted_by_keys(rays, keys);
}

}  // namespace lsb
