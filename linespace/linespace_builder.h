#pragma once
/// Set-up of the line spaces (paper, section 3.3, Algorithm 2): the line space of an inner
/// node is the OR of the atlas masks of its non-empty children. One packed line space per
/// inner node (15 N^4 bits), computed in parallel over the nodes (oneTBB).
#include <array>
#include <cstdint>
#include <vector>

#include "linespace/mask_atlas.h"
#include "linespace/ntree_node.h"
#include "linespace/shaft.h"

namespace lsb {

struct LineSpaces {
    std::uint32_t words_per_node = 0;  ///< shaft_words(N)
    std::vector<std::uint64_t> bits;   ///< node-major
    /// Per depth, the largest ray scale (|origin| + |root box coordinates|, max norm) whose
    /// float entry and exit points are provably within the atlas's cell margin; rays of a
    /// larger scale do not look up line spaces at that depth (see ntree_traversal.h).
    std::array<float, kNTreeMaxDepth + 1> max_ray_scale{};

    const std::uint64_t* of(std::uint32_t node) const { return bits.data() + std::size_t(node) * words_per_node; }
    bool shaft_is_empty(std::uint32_t node, std::uint32_t shaft) const { return !shaft_bit(of(node), shaft); }
    std::uint64_t bytes() const { return bits.capacity() * sizeof(std::uint64_t); }
};

/// Bytes of one node's line space.
inline std::uint64_t line_space_bytes(int n) { return std::uint64_t(shaft_words(n)) * sizeof(std::uint64_t); }

/// Relative float error bound (in units of the ray scale) that the traversal assumes for its
/// entry, exit and hit points: 32 units in the last place, about three times what the slab
/// test, the point evaluation and the shared intersectors can accumulate.
inline constexpr float kPointErrorBound = 32.0f / 16777216.0f;

LineSpaces build_line_spaces(const NTree& tree, const MaskAtlas& atlas);

}  // namespace lsb
