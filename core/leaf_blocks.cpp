#include "core/leaf_blocks.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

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
    const std::uint64_t block = slot / kBlockLanes;
    while (blocks_.size() <= block) {
        blocks_.emplace_back();
        for (std::uint32_t lane = 0; lane < kBlockLanes; ++lane) fill_lane(scene, blocks_.back(), lane, kNoHit);
    }
    fill_lane(scene, blocks_[block], std::uint32_t(slot % kBlockLanes), id);
}

LeafBlocks::LeafBlocks(const Scene& scene, std::span<const std::uint32_t> ids) {
    if (ids.size() % kBlockLanes != 0) throw std::invalid_argument("LeafBlocks: ids not padded to whole blocks");
    blocks_.resize(ids.size() / kBlockLanes);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks_.size(), 1024), [&](const auto& range) {
        for (std::size_t b = range.begin(); b != range.end(); ++b) {
            for (std::uint32_t lane = 0; lane < kBlockLanes; ++lane)
                fill_lane(scene, blocks_[b], lane, ids[b * kBlockLanes + lane]);
        }
    });
}

}  // namespace lsb
