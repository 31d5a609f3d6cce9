#include "linespace/shaft_table.h"

#include "linespace/linespace_builder.h"

namespace lsb {

std::uint64_t shaft_table_bytes(int n, int m) {
    return ShaftRows::bytes_for(n, m) + std::uint64_t(n) + 6ull * std::uint64_t(n) * cell_words(n) * sizeof(std::uint64_t);
}

int shaft_table_resolution(int n, std::uint64_t tree_bytes) {
    int m = 2;
    for (int k = 3; k <= n; ++k)
        if (double(shaft_table_bytes(n, k)) <= kShaftTableShare * double(tree_bytes)) m = k;
    return m;
}

ShaftTable build_shaft_table(const NTree& tree, int m) {
    ShaftTable t;
    const int n = tree.n;
    t.n = n;
    t.m = m;
    t.rows = ShaftRows(n, m);
    t.coarse.resize(std::size_t(n));
    for (int u = 0; u < n; ++u) t.coarse[std::size_t(u)] = std::uint8_t(u * m / n);
    const std::uint32_t words = t.rows.words_per_row();
    t.ahead.assign(6 * std::size_t(n) * words, 0);
    for (int axis = 0; axis < 3; ++axis)
        for (int side = 0; side < 2; ++side)
            for (int i = 0; i < n; ++i) {
                std::uint64_t* out = t.ahead.data() + (std::size_t(2 * axis + side) * std::size_t(n) + std::size_t(i)) * words;
                for (int z = 0; z < n; ++z)
                    for (int y = 0; y < n; ++y)
                        for (int x = 0; x < n; ++x) {
                            const int c[3] = {x, y, z};
                            if (side == 0 ? c[axis] < i : c[axis] > i) continue;
                            const std::uint32_t cell = cell_index(n, x, y, z);
                            out[cell >> 6] |= std::uint64_t(1) << (cell & 63u);
                        }
            }
    t.max_ray_scale = trusted_ray_scales(tree);
    return t;
}

}  // namespace lsb
