// Cell expansion: per empty child cell, the all-empty box the traversal may jump across.
#include "linespace/cell_expansion.h"

#include <tbb/parallel_for.h>

namespace lsb {
namespace {

/// Occupied children of one node in any box of cells, in O(1) by 3D prefix sums.
class OccupancyCounts {
public:
    OccupancyCounts(const NTree& tree, std::uint32_t node) : n_(tree.n), sum_(std::size_t(n_ + 1) * (n_ + 1) * (n_ + 1)) {
        const OccupancyWord* occ = tree.occupancy_of(node);
        for (int z = 0; z < n_; ++z)
            for (int y = 0; y < n_; ++y)
                for (int x = 0; x < n_; ++x) {
                    const int v = NTree::is_occupied(occ, cell_index(n_, x, y, z)) ? 1 : 0;
                    at(x + 1, y + 1, z + 1) = v + at(x, y + 1, z + 1) + at(x + 1, y, z + 1) + at(x + 1, y + 1, z) -
                                              at(x, y, z + 1) - at(x, y + 1, z) - at(x + 1, y, z) + at(x, y, z);
                }
    }
    /// Whether the cells [lo, hi] (inclusive, per axis) are all empty.
    bool empty(const int lo[3], const int hi[3]) const {
        const int x0 = lo[0], y0 = lo[1], z0 = lo[2], x1 = hi[0] + 1, y1 = hi[1] + 1, z1 = hi[2] + 1;
        return get(x1, y1, z1) - get(x0, y1, z1) - get(x1, y0, z1) - get(x1, y1, z0) + get(x0, y0, z1) + get(x0, y1, z0) +
                   get(x1, y0, z0) - get(x0, y0, z0) ==
               0;
    }

private:
    int& at(int x, int y, int z) { return sum_[(std::size_t(z) * (n_ + 1) + y) * (n_ + 1) + x]; }
    int get(int x, int y, int z) const { return sum_[(std::size_t(z) * (n_ + 1) + y) * (n_ + 1) + x]; }
    int n_;
    std::vector<int> sum_;
};

/// The box grown from empty cell c, as an ExpansionWord.
ExpansionWord grow_box(const OccupancyCounts& counts, int n, const int c[3]) {
    int lo[3] = {c[0], c[1], c[2]}, hi[3] = {c[0], c[1], c[2]};
    for (bool grew = true; grew;) {
        grew = false;
        for (int face = 0; face < 6; ++face) {
            const int a = face / 2;
            const bool up = face % 2 == 1;
            if (up ? hi[a] == n - 1 : lo[a] == 0) continue;
            // The slab the face would add.
            int s_lo[3] = {lo[0], lo[1], lo[2]}, s_hi[3] = {hi[0], hi[1], hi[2]};
            s_lo[a] = s_hi[a] = up ? hi[a] + 1 : lo[a] - 1;
            if (!counts.empty(s_lo, s_hi)) continue;
            (up ? hi[a] : lo[a]) += up ? 1 : -1;
            grew = true;
        }
    }
    ExpansionWord word = 0;
    for (int a = 0; a < 3; ++a)
        word |= ExpansionWord(c[a] - lo[a]) << expansion_shift(a, -1) | ExpansionWord(hi[a] - c[a]) << expansion_shift(a, 1);
    return word;
}

}  // namespace

std::uint64_t cell_expansion_bytes(int n, std::uint64_t inner_nodes) {
    return inner_nodes * std::uint64_t(n) * std::uint64_t(n) * std::uint64_t(n) * sizeof(ExpansionWord);
}

CellExpansion build_cell_expansion(const NTree& tree) {
    CellExpansion e;
    e.cells_per_node = tree.cells_per_node();
    e.words.assign(tree.nodes.size() * std::size_t(e.cells_per_node), 0);
    const int n = tree.n;
    tbb::parallel_for(std::size_t(0), tree.nodes.size(), [&](std::size_t node) {
        const OccupancyCounts counts(tree, std::uint32_t(node));
        const OccupancyWord* occ = tree.occupancy_of(std::uint32_t(node));
        ExpansionWord* out = e.words.data() + node * e.cells_per_node;
        for (int z = 0; z < n; ++z)
            for (int y = 0; y < n; ++y)
                for (int x = 0; x < n; ++x) {
                    const std::uint32_t cell = cell_index(n, x, y, z);
                    const int c[3] = {x, y, z};
                    if (!NTree::is_occupied(occ, cell)) out[cell] = grow_box(counts, n, c);
                }
    });
    return e;
}

}  // namespace lsb
