#pragma once
/// Set-up of the line spaces (paper, section 3.3, Algorithm 2): the line space of an inner
/// node is the OR of the atlas masks of its non-empty children (15 N^4 bits, packed),
/// computed in parallel over the nodes (oneTBB).
///
/// Which nodes carry one: with share = 0 every inner node (the paper's structure); with
/// share = P > 0 only the best-scoring nodes (box area x sampled fraction of empty shafts)
/// whose bits and index fit in P % of the N-tree's own bytes (DESIGN.md, "Line spaces for
/// some nodes only"). A node without a line space is walked as by the plain N-tree.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "linespace/mask_atlas.h"
#include "linespace/ntree_builder.h"
#include "linespace/ntree_node.h"
#include "linespace/shaft.h"

namespace lsb {

inline constexpr std::uint32_t kNoLineSpace = 0xffffffffu;
/// Groups of 512 shafts (one cache line of a mask) sampled per node by the selection score.
inline constexpr std::uint32_t kSampleGroups = 16;

struct LineSpaces {
    std::uint32_t words_per_node = 0;  ///< shaft_words(N)
    std::vector<std::uint64_t> bits;   ///< one line space per selected node, in node order
    /// Per inner node, the index of its line space in `bits`, or kNoLineSpace; empty when no
    /// node is selected.
    std::vector<std::uint32_t> slot_of_node;
    /// Per depth, the largest ray scale (|origin| + |root box coordinates|, max norm) whose
    /// float entry and exit points are provably within the atlas's cell margin; rays of a
    /// larger scale do not look up line spaces at that depth (see ntree_traversal.h).
    std::array<float, kNTreeMaxDepth + 1> max_ray_scale{};

    /// The line space of an inner node, or nullptr when it has none (one load of the index);
    /// only while stored() > 0 (the traversal is given no LineSpaces otherwise).
    const std::uint64_t* of(std::uint32_t node) const {
        const std::uint32_t slot = slot_of_node[node];
        return slot == kNoLineSpace ? nullptr : bits.data() + std::size_t(slot) * words_per_node;
    }
    std::uint32_t stored() const { return words_per_node ? std::uint32_t(bits.size() / words_per_node) : 0; }
    std::uint64_t bytes() const { return bits.capacity() * sizeof(std::uint64_t); }
    std::uint64_t index_bytes() const { return slot_of_node.capacity() * sizeof(std::uint32_t); }
};

/// Bytes of one node's line space.
inline std::uint64_t line_space_bytes(int n) { return std::uint64_t(shaft_words(n)) * sizeof(std::uint64_t); }

/// Bytes the line spaces of `tree` may take under `share_percent` (0: every inner node),
/// bits and index together: the most build_line_spaces stores.
std::uint64_t line_space_budget(const NTree& tree, int share_percent);

/// Relative float error bound (in units of the ray scale) that the traversal assumes for its
/// entry, exit and hit points: 32 units in the last place, about three times what the slab
/// test, the point evaluation and the shared intersectors can accumulate.
inline constexpr float kPointErrorBound = 32.0f / 16777216.0f;

/// The budget check of a line-space structure while its tree grows (ntree_builder.h): the
/// tree, the mask atlas (freed after the set-up, but held with everything else at its peak)
/// and, for share 0, one line space and its index entry per inner node. A share is charged
/// once the tree's size is known: check_share_budget.
NTreeBudgetCheck line_space_budget_check(const std::string& structure, int n, int share_percent, std::uint64_t budget);
/// The set-up's peak for share > 0 (tree, atlas and the share's line spaces) against the
/// budget (0: none); throws InputError.
void check_share_budget(const NTree& tree, int share_percent, const std::string& structure, std::uint64_t budget);

/// Per depth, the largest ray scale (|origin| + |root box|, max norm) whose line-space lookups
/// are trusted: the float entry and exit points stay within the atlas's cell margin.
std::array<float, kNTreeMaxDepth + 1> trusted_ray_scales(const NTree& tree);

/// Algorithm 2 for every inner node (share_percent = 0) or for the selected ones (see above).
LineSpaces build_line_spaces(const NTree& tree, const MaskAtlas& atlas, int share_percent = 0);

/// The counting line space (`linespace:...,count=1`, the paper's second future-work idea): per
/// inner node and shaft, how many non-empty children the shaft's hull touches; a shaft is
/// non-empty iff its count is > 0. A child that becomes empty or non-empty changes its node's
/// counts by its atlas mask, and the bits the lookups read follow, without a rebuild.
/// Counters have the smallest width that cannot overflow: 1 byte when N^3 <= 255, else 2.
class LineSpaceCounts {
public:
    LineSpaceCounts() = default;
    /// Counts of every inner node, from its occupied children (`spaces` must hold every one).
    LineSpaceCounts(const NTree& tree, const MaskAtlas& atlas);

    /// Child `cell` of inner node `node` became non-empty (delta +1) or empty (-1).
    void count_child(LineSpaces& spaces, const MaskAtlas& atlas, std::uint32_t node, std::uint32_t cell, int delta);
    std::uint32_t count(std::uint32_t node, std::uint32_t shaft) const;
    /// A new inner node appended to the tree (an update's split): zero counts and bits.
    void add_node(LineSpaces& spaces);
    /// Inner node `node` reused for another cell: its counts and bits back to zero.
    void clear_node(LineSpaces& spaces, std::uint32_t node);
    /// Gives back the capacity the counts and bits grew beyond a quarter over their size.
    void trim(LineSpaces& spaces);
    /// Only the inner nodes `kept` (old indices, in their new order) stay, counts and line
    /// spaces renumbered with them: for an update that drops unreachable nodes.
    void keep_nodes(LineSpaces& spaces, const std::vector<std::uint32_t>& kept);
    int width() const { return width_; }
    std::uint64_t bytes() const { return counts8_.capacity() + counts16_.capacity() * sizeof(std::uint16_t); }

private:
    /// Calls f with the counts in use (counts8_ or counts16_).
    template <class F>
    void with_counts(F&& f) {
        if (width_ == 1) f(counts8_);
        else f(counts16_);
    }
    int width_ = 1;
    std::uint32_t shafts_ = 0;
    std::vector<std::uint8_t> counts8_;    ///< node-major, one per shaft, when width_ is 1
    std::vector<std::uint16_t> counts16_;  ///< the same when width_ is 2
};

}  // namespace lsb
