#include "linespace/linespace_builder.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <limits>

namespace lsb {

LineSpaces build_line_spaces(const NTree& tree, const MaskAtlas& atlas) {
    LineSpaces ls;
    ls.words_per_node = atlas.words_per_mask();
    ls.bits.assign(tree.nodes.size() * std::size_t(ls.words_per_node), 0);
    const std::uint32_t cells = tree.cells_per_node(), words = ls.words_per_node;

    // Algorithm 2, lines 3-6, for every inner node at once (the recursion of lines 7-9 is
    // the loop over all inner nodes): OR the masks of the non-empty children.
    tbb::parallel_for(std::size_t(0), tree.nodes.size(), [&](std::size_t node) {
        std::uint64_t* out = ls.bits.data() + node * words;
        const OccupancyWord* occ = tree.occupancy_of(std::uint32_t(node));
        for (std::uint32_t c = 0; c < cells; ++c) {
            if (!NTree::is_occupied(occ, c)) continue;
            const std::uint64_t* mask = atlas.mask(c);
            for (std::uint32_t w = 0; w < words; ++w) out[w] |= mask[w];
        }
    });

    // The entry and exit points of a lookup are trusted at a depth when three times the
    // point error bound stays within the atlas's cell margin of the smallest child cell there
    // (an off point, an off hit and the segment between them; see ntree_traversal.h).
    ls.max_ray_scale.fill(0.0f);
    std::array<float, kNTreeMaxDepth + 1> min_cell;
    min_cell.fill(std::numeric_limits<float>::infinity());
    for (const NTreeNode& node : tree.nodes)
        min_cell[node.depth] = std::min(min_cell[node.depth], min_component(node.cell));
    const float margin = float(kAtlasCellMargin) / float(kAtlasScale);
    for (std::size_t d = 0; d < min_cell.size(); ++d)
        if (min_cell[d] != std::numeric_limits<float>::infinity())
            ls.max_ray_scale[d] = margin * min_cell[d] / (3.0f * kPointErrorBound);
    return ls;
}

}  // namespace lsb
