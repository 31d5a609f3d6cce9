#pragma once
/// The primitives of a structure's leaves (cells), laid out for the 8-wide leaf test: the ids of
/// all leaves in one array whose slots form blocks of 8, and per block its 8 ids and the SoA
/// rows of their data, copied from the scene (triangles: the 9 vertex coordinates a.x .. c.z;
/// spheres: centre x, y, z and radius), in 5 consecutive cache lines. A leaf is a range of
/// slots; a leaf of at most 8 ids lies inside one block, a longer one starts at a block, so the
/// test loads whole rows instead of gathering vertices by id, and the scalar test of a lane
/// reads the same lines. Unused slots hold kNoHit. Degenerate triangles (never hit) get none.
#include <cstdint>
#include <span>
#include <vector>

#include "core/budget.h"
#include "core/scene.h"

namespace lsb {

inline constexpr std::uint32_t kBlockLanes = 8;

/// One block of 8 slots: ids and rows (320 bytes).
struct alignas(64) PrimBlock {
    std::uint32_t id[kBlockLanes];
    float row[9][kBlockLanes];

    Triangle triangle(std::uint32_t lane) const {
        return {{row[0][lane], row[1][lane], row[2][lane]},
                {row[3][lane], row[4][lane], row[5][lane]},
                {row[6][lane], row[7][lane], row[8][lane]}};
    }
    Sphere sphere(std::uint32_t lane) const { return {{row[0][lane], row[1][lane], row[2][lane]}, row[3][lane]}; }
};
static_assert(sizeof(PrimBlock) == 320);

/// The first slot of a leaf of `count` ids appended to an id array of `size` slots.
inline std::uint64_t leaf_start(std::uint64_t size, std::uint64_t count) {
    const std::uint64_t lane = size % kBlockLanes;
    if (lane == 0 || (count <= kBlockLanes && lane + count <= kBlockLanes)) return size;
    return size + (kBlockLanes - lane);
}

/// Appends a leaf's ids, after the kNoHit padding leaf_start asks for; returns its first slot.
inline std::uint64_t append_leaf(std::vector<std::uint32_t>& ids, const std::uint32_t* begin, const std::uint32_t* end) {
    const std::uint64_t first = leaf_start(ids.size(), std::uint64_t(end - begin));
    ids.resize(first, kNoHit);
    ids.insert(ids.end(), begin, end);
    return first;
}

/// Pads an id array to whole blocks, so that every block's 8 ids can be loaded at once.
inline void pad_to_blocks(std::vector<std::uint32_t>& ids) {
    ids.resize((ids.size() + kBlockLanes - 1) / kBlockLanes * kBlockLanes, kNoHit);
}

/// The rows of every block of an id array padded to whole blocks.
class LeafBlocks {
public:
    LeafBlocks() = default;
    /// Copies the scene's data for every slot of `ids` (parallel over blocks).
    LeafBlocks(const Scene& scene, std::span<const std::uint32_t> ids);

    const PrimBlock* data() const { return blocks_.data(); }
    std::uint64_t bytes() const { return blocks_.capacity() * sizeof(PrimBlock); }
    /// Slots the blocks cover.
    std::uint64_t slots() const { return blocks_.size() * kBlockLanes; }
    /// Slot `slot` (< slots()) now holds `id` (kNoHit: nothing). For the structures that
    /// update their leaves in place.
    void assign(const Scene& scene, std::uint64_t slot, std::uint32_t id);
    /// The blocks now cover `ids` (padded to whole blocks), and slots from `from` on are copied
    /// afresh from the scene: for ids appended or rewritten since the blocks last followed them.
    /// Grows to exactly the blocks needed (parallel over blocks).
    void follow(const Scene& scene, std::span<const std::uint32_t> ids, std::uint64_t from);
    /// Gives back the capacity held beyond a quarter over the blocks in use.
    void trim() { trim_capacity(blocks_); }

private:
    std::vector<PrimBlock> blocks_;
};

/// What a leaf loop reads of a structure: its blocks (slot s is lane s % 8 of block s / 8).
struct LeafData {
    const PrimBlock* blocks = nullptr;
    std::uint32_t id(std::uint64_t slot) const { return blocks[slot / kBlockLanes].id[slot % kBlockLanes]; }
};

}  // namespace lsb
