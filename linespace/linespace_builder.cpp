#include "linespace/linespace_builder.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <bit>
#include <cstring>
#include <limits>
#include <numeric>

#include "core/budget.h"

namespace lsb {
namespace {

/// The valid shaft bits of word w of a line space (the last words are padding).
std::uint64_t valid_bits(std::uint32_t shafts, std::uint32_t w) {
    const std::uint64_t first = std::uint64_t(w) * 64;
    if (first >= shafts) return 0;
    const std::uint64_t count = std::min<std::uint64_t>(64, shafts - first);
    return count == 64 ? ~std::uint64_t(0) : (std::uint64_t(1) << count) - 1;
}

/// Counts of one type as lanes of a 64-bit word (SWAR): 8 byte counts or 4 16-bit ones.
template <class Count>
struct CountLanes {
    static constexpr std::uint32_t kLanes = 8 / sizeof(Count), kBits = 8 * sizeof(Count);
    static constexpr std::uint64_t kHigh = kBits == 8 ? 0x8080808080808080u : 0x8000800080008000u;
    /// Moves lane k's top bit to bit 64 - kLanes + k (the shifted copies never meet or carry).
    static constexpr std::uint64_t kGather = kBits == 8 ? 0x0002040810204081u : 0x0000200040008001u;
    /// spread[b]: lane k holds bit k of b.
    static constexpr std::array<std::uint64_t, 1u << kLanes> spread = [] {
        std::array<std::uint64_t, 1u << kLanes> t{};
        for (std::uint32_t b = 0; b < t.size(); ++b)
            for (std::uint32_t k = 0; k < kLanes; ++k) t[b] |= std::uint64_t(b >> k & 1u) << (kBits * k);
        return t;
    }();
    /// Bit k set iff lane k of x is non-zero.
    static std::uint64_t nonzero(std::uint64_t x) { return ((((x & ~kHigh) + ~kHigh) | x) & kHigh) * kGather >> (64 - kLanes); }
};

/// Adds delta (+1 or -1) to the `lanes` (<= 64) consecutive counts whose bits `word` sets,
/// and returns which of the lanes are non-zero afterwards. A word of counts at a time, not a
/// set bit at a time. No lane carries into the next: a count stays in [0, N^3].
template <class Count>
std::uint64_t add_word(Count* counts, std::uint64_t word, int delta, std::uint32_t lanes) {
    using L = CountLanes<Count>;
    const std::uint64_t sign = std::uint64_t(std::int64_t(delta));  // x + s * sign: x + s or x - s
    std::uint64_t nonzero = 0;
    std::uint32_t b = 0;
    for (; b + L::kLanes <= lanes; b += L::kLanes) {
        std::uint64_t x;
        std::memcpy(&x, counts + b, sizeof x);
        x += L::spread[(word >> b) & ((1u << L::kLanes) - 1)] * sign;
        std::memcpy(counts + b, &x, sizeof x);
        nonzero |= L::nonzero(x) << b;
    }
    for (; b < lanes; ++b) {  // the last word of an odd N's line space
        counts[b] = Count(counts[b] + Count((word >> b) & 1u) * delta);
        nonzero |= std::uint64_t(counts[b] != 0) << b;
    }
    return nonzero;
}

/// Adds a child's atlas mask, times delta, to one node's counts; when `bits` is given, its
/// words that the mask touches become the node's non-empty shafts.
template <class Count>
void add_mask(Count* counts, const std::uint64_t* mask, std::uint32_t shafts, int delta, std::uint64_t* bits) {
    for (std::uint32_t w = 0, first = 0; first < shafts; ++w, first += 64) {
        if (mask[w] == 0) continue;
        const std::uint64_t nonzero = add_word(counts + first, mask[w], delta, std::min(64u, shafts - first));
        if (bits) bits[w] = nonzero;
    }
}

/// Surface area of the node's box times the sampled fraction of its empty shafts (see the
/// header): the OR of the occupied children's masks on every stride-th group of 512 shafts
/// (one cache line of each mask), at least kSampleGroups groups when there are that many.
double selection_score(const NTree& tree, const MaskAtlas& atlas, std::uint32_t node) {
    const std::uint32_t shafts = shaft_count(tree.n), groups = (shafts + 511) / 512;
    const std::uint32_t stride = std::max(1u, groups / kSampleGroups);
    std::vector<std::uint64_t> sample((groups + stride - 1) / stride * 8, 0);
    const OccupancyWord* occ = tree.occupancy_of(node);
    for (std::uint32_t w = 0; w < tree.occupancy_words; ++w) {
        for (std::uint64_t bits = occ[w].bits; bits != 0; bits &= bits - 1) {
            const std::uint64_t* mask = atlas.mask(w * 64 + std::uint32_t(std::countr_zero(bits)));
            for (std::size_t g = 0; g * 8 < sample.size(); ++g)
                for (std::uint32_t k = 0; k < 8; ++k) sample[g * 8 + k] |= mask[g * stride * 8 + k];
        }
    }
    std::uint64_t sampled = 0, empty = 0;
    for (std::size_t g = 0; g * 8 < sample.size(); ++g)
        for (std::uint32_t k = 0; k < 8; ++k) {
            const std::uint64_t valid = valid_bits(shafts, std::uint32_t(g * stride * 8 + k));
            sampled += std::uint64_t(std::popcount(valid));
            empty += std::uint64_t(std::popcount(~sample[g * 8 + k] & valid));
        }
    const NTreeNode& n = tree.nodes[node];
    const double ex = double(n.hi.x) - n.lo.x, ey = double(n.hi.y) - n.lo.y, ez = double(n.hi.z) - n.lo.z;
    const double area = 2.0 * (ex * ey + ey * ez + ez * ex);
    return area * double(empty) / double(sampled);
}

/// The nodes that get a line space, in node order: all of them for share 0, otherwise the
/// best scores (ties by node index) while bits and index fit in the budget.
std::vector<std::uint32_t> select_nodes(const NTree& tree, const MaskAtlas& atlas, int share_percent) {
    const auto count = std::uint32_t(tree.nodes.size());
    std::vector<std::uint32_t> order(count);
    std::iota(order.begin(), order.end(), 0u);
    if (share_percent == 0) return order;

    const std::uint64_t budget = line_space_budget(tree, share_percent);
    const std::uint64_t index = std::uint64_t(count) * sizeof(std::uint32_t);
    const std::uint64_t fit = budget < index ? 0 : (budget - index) / line_space_bytes(tree.n);
    if (fit == 0) return {};

    std::vector<double> score(count);
    tbb::parallel_for(std::uint32_t(0), count, [&](std::uint32_t i) { score[i] = selection_score(tree, atlas, i); });
    std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
        return score[a] != score[b] ? score[a] > score[b] : a < b;
    });
    std::vector<std::uint32_t> chosen;
    for (std::uint32_t i : order) {
        if (chosen.size() == fit || score[i] <= 0.0) break;
        chosen.push_back(i);
    }
    std::sort(chosen.begin(), chosen.end());
    return chosen;
}

}  // namespace

std::uint64_t line_space_budget(const NTree& tree, int share_percent) {
    const std::uint64_t inner = tree.nodes.size();
    const std::uint64_t all = inner * (line_space_bytes(tree.n) + sizeof(std::uint32_t));
    if (share_percent == 0) return all;
    const std::uint64_t share = tree.bytes() * std::uint64_t(share_percent) / 100;
    return std::min(all, share);
}

NTreeBudgetCheck line_space_budget_check(const std::string& structure, int n, int share_percent, std::uint64_t budget) {
    if (budget == 0) return {};
    return [=](const NTreeSize& size) {
        const std::uint64_t atlas = MaskAtlas::bytes_for(n);
        const std::uint64_t spaces = share_percent == 0 ? size.inner_nodes * (line_space_bytes(n) + sizeof(std::uint32_t)) : 0;
        const std::uint64_t needed = atlas + size.bytes() + spaces;
        if (needed <= budget) return;
        std::string parts = "mask atlas " + format_bytes(atlas) + ", " + size.parts();
        if (spaces) parts += ", their line spaces " + format_bytes(spaces);
        throw over_budget(structure, needed, parts, budget);
    };
}

void check_share_budget(const NTree& tree, int share_percent, const std::string& structure, std::uint64_t budget) {
    if (budget == 0) return;
    const std::uint64_t bytes = tree.bytes();
    const std::uint64_t ls = line_space_budget(tree, share_percent), atlas = MaskAtlas::bytes_for(tree.n);
    const std::uint64_t needed = bytes + atlas + ls;
    if (needed > budget)
        throw over_budget(structure, needed,
                          "mask atlas " + format_bytes(atlas) + ", tree " + format_bytes(bytes) + ", line spaces " +
                              format_bytes(ls),
                          budget);
}

LineSpaces build_line_spaces(const NTree& tree, const MaskAtlas& atlas, int share_percent) {
    LineSpaces ls;
    ls.words_per_node = atlas.words_per_mask();
    const std::vector<std::uint32_t> chosen = select_nodes(tree, atlas, share_percent);
    if (!chosen.empty()) {
        ls.slot_of_node.assign(tree.nodes.size(), kNoLineSpace);
        for (std::size_t s = 0; s < chosen.size(); ++s) ls.slot_of_node[chosen[s]] = std::uint32_t(s);
    }
    ls.bits.assign(chosen.size() * std::size_t(ls.words_per_node), 0);
    const std::uint32_t cells = tree.cells_per_node(), words = ls.words_per_node;

    // Algorithm 2, lines 3-6, for every chosen inner node at once (the recursion of lines 7-9
    // is the loop over the nodes): OR the masks of the non-empty children.
    tbb::parallel_for(std::size_t(0), chosen.size(), [&](std::size_t s) {
        std::uint64_t* out = ls.bits.data() + s * words;
        const OccupancyWord* occ = tree.occupancy_of(chosen[s]);
        for (std::uint32_t c = 0; c < cells; ++c) {
            if (!NTree::is_occupied(occ, c)) continue;
            const std::uint64_t* mask = atlas.mask(c);
            for (std::uint32_t w = 0; w < words; ++w) out[w] |= mask[w];
        }
    });

    ls.max_ray_scale = trusted_ray_scales(tree);
    return ls;
}

std::array<float, kNTreeMaxDepth + 1> trusted_ray_scales(const NTree& tree) {
    // Trusted at a depth when three times the point error bound stays within the atlas's cell
    // margin of the smallest child cell there (an off point, an off hit and the segment
    // between them: DESIGN.md, "Why a line-space skip never loses a hit").
    std::array<float, kNTreeMaxDepth + 1> scale, min_cell;
    scale.fill(0.0f);
    min_cell.fill(std::numeric_limits<float>::infinity());
    for (const NTreeNode& node : tree.nodes)
        min_cell[node.depth] = std::min(min_cell[node.depth], min_component(node.cell));
    const float margin = float(kAtlasCellMargin) / float(kAtlasScale);
    for (std::size_t d = 0; d < min_cell.size(); ++d)
        if (min_cell[d] != std::numeric_limits<float>::infinity())
            scale[d] = margin * min_cell[d] / (3.0f * kPointErrorBound);
    return scale;
}

LineSpaceCounts::LineSpaceCounts(const NTree& tree, const MaskAtlas& atlas)
    : width_(tree.cells_per_node() <= 255 ? 1 : 2), shafts_(shaft_count(tree.n)) {
    const std::uint32_t cells = tree.cells_per_node();
    with_counts([&](auto& counts) {
        counts.assign(tree.nodes.size() * std::size_t(shafts_), 0);
        tbb::parallel_for(std::size_t(0), tree.nodes.size(), [&](std::size_t node) {
            const OccupancyWord* occ = tree.occupancy_of(std::uint32_t(node));
            for (std::uint32_t c = 0; c < cells; ++c)
                if (NTree::is_occupied(occ, c)) add_mask(counts.data() + node * shafts_, atlas.mask(c), shafts_, 1, nullptr);
        });
    });
}

std::uint32_t LineSpaceCounts::count(std::uint32_t node, std::uint32_t shaft) const {
    const std::size_t at = std::size_t(node) * shafts_ + shaft;
    return width_ == 1 ? counts8_[at] : counts16_[at];
}

void LineSpaceCounts::count_child(LineSpaces& spaces, const MaskAtlas& atlas, std::uint32_t node, std::uint32_t cell,
                                  int delta) {
    std::uint64_t* bits = spaces.bits.data() + std::size_t(spaces.slot_of_node[node]) * spaces.words_per_node;
    with_counts([&](auto& counts) { add_mask(counts.data() + std::size_t(node) * shafts_, atlas.mask(cell), shafts_, delta, bits); });
}

namespace {
/// Appends `more` zeros; a full vector grows by an eighth, not doubles, so that the trim after
/// an update (at a quarter over) keeps the room instead of copying everything back.
template <class Vector>
void append_zeros(Vector& v, std::size_t more) {
    if (v.size() + more > v.capacity()) v.reserve(v.size() + more + v.size() / 8);
    v.resize(v.size() + more, 0);
}
}  // namespace

void LineSpaceCounts::add_node(LineSpaces& spaces) {
    spaces.slot_of_node.push_back(spaces.stored());
    append_zeros(spaces.bits, spaces.words_per_node);
    with_counts([&](auto& counts) { append_zeros(counts, shafts_); });
}

void LineSpaceCounts::clear_node(LineSpaces& spaces, std::uint32_t node) {
    std::fill_n(spaces.bits.begin() + std::size_t(spaces.slot_of_node[node]) * spaces.words_per_node,
                spaces.words_per_node, std::uint64_t(0));
    with_counts([&](auto& counts) { std::fill_n(counts.begin() + std::size_t(node) * shafts_, shafts_, 0); });
}

void LineSpaceCounts::keep_nodes(LineSpaces& spaces, const std::vector<std::uint32_t>& kept) {
    with_counts([&](auto& counts) {
        std::remove_reference_t<decltype(counts)> next(kept.size() * std::size_t(shafts_));
        for (std::size_t k = 0; k < kept.size(); ++k)
            std::copy_n(counts.begin() + std::size_t(kept[k]) * shafts_, shafts_, next.begin() + k * shafts_);
        counts = std::move(next);
    });
    std::vector<std::uint64_t> bits;
    std::vector<std::uint32_t> slots(kept.size(), kNoLineSpace);
    for (std::size_t k = 0; k < kept.size(); ++k) {
        const std::uint32_t slot = spaces.slot_of_node[kept[k]];
        if (slot == kNoLineSpace) continue;
        slots[k] = std::uint32_t(bits.size() / spaces.words_per_node);
        bits.insert(bits.end(), spaces.bits.begin() + std::size_t(slot) * spaces.words_per_node,
                    spaces.bits.begin() + std::size_t(slot + 1) * spaces.words_per_node);
    }
    spaces.bits = std::move(bits), spaces.slot_of_node = std::move(slots);
}

void LineSpaceCounts::trim(LineSpaces& spaces) {
    trim_capacity(spaces.bits), trim_capacity(spaces.slot_of_node), trim_capacity(counts8_), trim_capacity(counts16_);
}

}  // namespace lsb
