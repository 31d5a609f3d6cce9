#include "core/leaf_blocks.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <stdexcept>

namespace lsb {

namespace {

/// Lane `lane` of `block` set to primitive `id`'s data (zeros for kNoHit).
void fill_lane(const Scene& scene, PrimBlock& block, std::uint32_t lane, std::uint32_t id) {
    float v[9] = {};
    block.id[lane] = id;
    if (id != kNoHit && id < scene.triangle_count()) {
        if (scene.degenerate[id]) throw std::invalid_argument("LeafBlocks: a degenerate triangle has a slot");
        const Triangle& t = scene.triangles[id];
        const Vec3 p[3] = {t.a, t.b, t.c};
        for (int k = 0; k < 3; ++k)
            for (int a = 0; a < 3; ++a) v[3 * k + a] = p[k][a];
    } else if (id != kNoHit) {
        const Sphere& s = scene.sphere(id);
        v[0] = s.center.x, v[1] = s.center.y, v[2] = s.center.z, v[3] = s.radius;
    }
    for (int r = 0; r < 9; ++r) block.row[r][lane] = v[r];
}

}  // namespace

void LeafBlocks::assign(const Scene& scene, std::uint64_t slot, std::uint32_t id) {
    fill_lane(scene, blocks_.at(slot / kBlockLanes), std::uint32_t(slot % kBlockLanes), id);
}

void LeafBlocks::follow(const Scene& scene, std::span<const std::uint32_t> ids, std::uint64_t from) {
    if (ids.size() % kBlockLanes != 0) throw std::invalid_argument("LeafBlocks: ids not padded to whole blocks");
    const std::size_t blocks = ids.size() / kBlockLanes;
    if (blocks > blocks_.capacity()) blocks_.reserve(blocks);  // not the doubling of resize
    blocks_.resize(blocks);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(std::min<std::size_t>(from / kBlockLanes, blocks), blocks, 1024),
                      [&](const auto& range) {
                          for (std::size_t b = range.begin(); b != range.end(); ++b)
                              for (std::uint32_t lane = 0; lane < kBlockLanes; ++lane)
                                  fill_lane(scene, blocks_[b], lane, ids[b * kBlockLanes + lane]);
                      });
}

LeafBlocks::LeafBlocks(const Scene& scene, std::span<const std::uint32_t> ids) { follow(scene, ids, 0); }

}  // namespace lsb
