#include "linespace/linespace_builder.h"

#include <algorithm>
#include <limits>

namespace lsb {

int line_space_resolution(int n, std::uint64_t tree_bytes) {
    int m = 2;
    for (int k = 3; k <= n; ++k)
        if (double(MaskAtlas::bytes_for(n, k)) <= kLineSpaceShare * double(tree_bytes)) m = k;
    return std::min(m, n);
}

LineSpaceTable build_line_space_table(const NTree& tree, int m) {
    LineSpaceTable t;
    const int n = tree.n;
    t.n = n;
    t.m = m;
    t.words = cell_words(n);
    t.atlas = MaskAtlas(n, m);
    t.coarse.resize(std::size_t(n));
    for (int u = 0; u < n; ++u) t.coarse[std::size_t(u)] = std::uint8_t(u * m / n);
    t.ahead.assign(std::size_t(6) * std::size_t(n) * t.words, 0);
    for (int axis = 0; axis < 3; ++axis)
        for (int side = 0; side < 2; ++side)
            for (int i = 0; i < n; ++i) {
                std::uint64_t* out = t.ahead.data() + (std::size_t(2 * axis + side) * std::size_t(n) + std::size_t(i)) * t.words;
                for (int z = 0; z < n; ++z)
                    for (int y = 0; y < n; ++y)
                        for (int x = 0; x < n; ++x) {
                            const int c[3] = {x, y, z};
                            if (side == 0 ? c[axis] < i : c[axis] > i) continue;
                            const std::uint32_t cell = cell_index(n, x, y, z);
                            out[cell >> 6] |= std::uint64_t(1) << (cell & 63u);
                        }
            }

    // The entry and exit points of a lookup are trusted at a depth when three times the
    // point error bound stays within the atlas's cell margin of the smallest child cell there
    // (an off point, an off cell and the segment between them; see ntree_traversal.h).
    t.max_ray_scale.fill(0.0f);
    std::array<float, kNTreeMaxDepth + 1> min_cell;
    min_cell.fill(std::numeric_limits<float>::infinity());
    for (const NTreeNode& node : tree.nodes)
        min_cell[node.depth] = std::min(min_cell[node.depth], min_component(node.cell));
    const float margin = float(kAtlasCellMargin) / float(kAtlasScale);
    for (std::size_t d = 0; d < min_cell.size(); ++d)
        if (min_cell[d] != std::numeric_limits<float>::infinity())
            t.max_ray_scale[d] = margin * min_cell[d] / (3.0f * kPointErrorBound);
    return t;
}

}  // namespace lsb
