#include "core/leaf_blocks.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <stdexcept>

namespace lsb {

LeafBlocks::LeafBlocks(const Scene& scene, std::span<const std::uint32_t> ids) {
    if (ids.size() % kBlockLanes != 0) throw std::invalid_argument("LeafBlocks: ids not padded to whole blocks");
    blocks_.resize(ids.size() / kBlockLanes);
    const std::uint32_t triangles = scene.triangle_count();
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks_.size(), 1024), [&](const auto& range) {
        for (std::size_t b = range.begin(); b != range.end(); ++b) {
            PrimBlock& block = blocks_[b];
            for (std::uint32_t lane = 0; lane < kBlockLanes; ++lane) {
                const std::uint32_t id = ids[b * kBlockLanes + lane];
                float v[9] = {};
                block.id[lane] = id;
                if (id == kNoHit) {
                } else if (id < triangles) {
                    if (scene.degenerate[id]) throw std::invalid_argument("LeafBlocks: a degenerate triangle has a slot");
                    const Triangle& t = scene.triangles[id];
                    const Vec3 p[3] = {t.a, t.b, t.c};
                    for (int k = 0; k < 3; ++k)
                        for (int a = 0; a < 3; ++a) v[3 * k + a] = p[k][a];
                } else {
                    const Sphere& s = scene.sphere(id);
                    v[0] = s.center.x, v[1] = s.center.y, v[2] = s.center.z, v[3] = s.radius;
                }
                for (int r = 0; r < 9; ++r) block.row[r][lane] = v[r];
            }
        }
    });
}

}  // namespace lsb
