#pragma once
/// The one interface every acceleration structure honours, Embree included. The harness
/// calls it once per chunk of rays (never per ray) and never knows which structure it drives.
#include <cstdint>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "core/ray.h"
#include "core/scene.h"

namespace lsb {

/// Depths node_entries tells apart; deeper entries count in the last slot.
inline constexpr int kEntryDepths = 8;

/// Machine-independent cost counters, summed over the rays of a chunk. The timed pass
/// passes nullptr; the counting pass passes a zeroed struct. HARNESS.md, "Counters", defines
/// each; the walk's parts (from empty_cells on) are what `lsbench explain` prices.
struct TraceCounters {
    std::uint64_t node_visits = 0;  ///< nodes (grid: cells) entered
    std::uint64_t prim_tests = 0;   ///< primitive intersection tests
    std::uint64_t ls_lookups = 0;   ///< line-space shaft lookups
    std::uint64_t ls_skips = 0;     ///< lookups that found an empty shaft
    std::uint64_t empty_cells = 0;  ///< cells stepped that hold nothing
    std::uint64_t leaf_visits = 0;  ///< non-empty leaves (cells) handed to the leaf loop
    std::uint64_t blocks = 0;       ///< 8-slot leaf blocks pre-tested with SIMD
    std::uint64_t lanes_kept = 0;   ///< lanes of those blocks the pre-test cannot reject
    std::uint64_t exact_tests = 0;  ///< scalar intersector calls (kept lanes not met before)
    std::uint64_t sphere_blocks = 0, sphere_exact_tests = 0;  ///< of those, blocks of spheres only, tests of spheres
    std::uint64_t cache_lines = 0;  ///< distinct 64-byte lines of the structure a ray reads, summed
    /// Of those, the ones a simulated 32 KiB, 512 KiB and 16 MiB cache would miss (core/cache_sim.h).
    std::uint64_t misses_32k = 0, misses_512k = 0, misses_16m = 0;
    /// What a free and perfect skip would save: the cells of walks that met no non-empty cell
    /// (and those walks), and the empty cells after a walk's last non-empty one.
    std::uint64_t skippable_cells = 0, skippable_walks = 0, tail_cells = 0;
    std::uint64_t expansion_jumps = 0;  ///< cell expansion: jumps across an empty box (each one cell of node_visits)
    std::uint64_t node_entries[kEntryDepths] = {};  ///< walks of inner nodes begun, by depth
    /// Packet traversal (packet=8): packets walked together, their rays, the rays traced
    /// alone, the subtrees a packet's ray walked alone where the packet spread, and the node
    /// entries where 2+ rays of a packet asked a line space, with how many of those all asked
    /// the same shaft. With lookup=tile (packet=64), the node entries at which a tile made its
    /// one test of a line space, and those at which it skipped the node.
    std::uint64_t packets = 0, packet_rays = 0, alone_rays = 0, ray_walks = 0, shaft_groups = 0, shared_shafts = 0;
    std::uint64_t tile_tests = 0, tile_skips = 0;

    TraceCounters& operator+=(const TraceCounters& o) {
        node_visits += o.node_visits;
        prim_tests += o.prim_tests;
        ls_lookups += o.ls_lookups;
        ls_skips += o.ls_skips;
        empty_cells += o.empty_cells;
        leaf_visits += o.leaf_visits;
        blocks += o.blocks;
        lanes_kept += o.lanes_kept;
        exact_tests += o.exact_tests;
        sphere_blocks += o.sphere_blocks;
        sphere_exact_tests += o.sphere_exact_tests;
        cache_lines += o.cache_lines;
        misses_32k += o.misses_32k;
        misses_512k += o.misses_512k;
        misses_16m += o.misses_16m;
        skippable_cells += o.skippable_cells;
        skippable_walks += o.skippable_walks;
        tail_cells += o.tail_cells;
        expansion_jumps += o.expansion_jumps;
        for (int d = 0; d < kEntryDepths; ++d) node_entries[d] += o.node_entries[d];
        packets += o.packets;
        packet_rays += o.packet_rays;
        alone_rays += o.alone_rays;
        ray_walks += o.ray_walks;
        shaft_groups += o.shaft_groups;
        shared_shafts += o.shared_shafts;
        tile_tests += o.tile_tests;
        tile_skips += o.tile_skips;
        return *this;
    }
    void enter_node(int depth) { ++node_entries[depth < kEntryDepths ? depth : kEntryDepths - 1]; }
};

/// Which counters a structure fills; the others are reported empty, not zero.
struct CounterSupport {
    bool node_visits = false;
    bool prim_tests = false;
    bool linespace = false;
    bool parts = false;       ///< empty_cells .. misses_16m and node_entries
    bool skip_bound = false;  ///< skippable_cells, skippable_walks, tail_cells
    bool expansion = false;   ///< expansion_jumps
    bool packets = false;     ///< packets .. tile_skips (packet traversal)
};

/// Bytes the structure itself holds (not the scene), by part.
struct MemoryReport {
    std::vector<std::pair<std::string, std::uint64_t>> parts;
    std::uint64_t total() const {
        std::uint64_t sum = 0;
        for (const auto& p : parts) sum += p.second;
        return sum;
    }
};

/// How alike the rays of a chunk are: coherent when neighbours start near each other and run
/// alike. The harness knows it from the kind of batch the chunk comes from (coherence_of in
/// harness/trace.h); incoherent is what a structure assumes when not told (Embree's default).
enum class Coherence : std::uint8_t { incoherent, coherent };

struct BuildOptions {
    int threads = 0;                        ///< 0: all hardware threads
    std::uint64_t memory_budget_bytes = 0;  ///< 0: no budget check
    /// A box the scene stays inside while an updatable structure is updated: its root box
    /// covers this box as well as the scene's bounds (empty: the bounds alone).
    Aabb room = Aabb::empty();
};

class Accel {
public:
    virtual ~Accel() = default;
    /// The structure argument it was made from, canonical (e.g. "linespace:N=9,d=3").
    virtual std::string spec() const = 0;
    /// Builds over the scene; the scene must outlive the structure.
    virtual void build(const Scene& scene, const BuildOptions& options) = 0;
    /// Closest hit per ray (tie rule of ray.h). Rays are traceable (see is_traceable).
    virtual void intersect(std::span<const Ray> rays, std::span<Hit> hits, TraceCounters* counters) const = 0;
    /// Any hit per ray in [tnear, tfar]: occluded[i] = 1 when something is hit.
    virtual void occluded(std::span<const Ray> rays, std::span<std::uint8_t> occluded,
                          TraceCounters* counters) const = 0;
    /// What the trace loop calls for each chunk: intersect() and occluded() told the chunk's
    /// coherence. A structure may use the hint to choose how it queries (Embree's stream mode
    /// passes it on as its context flag), never what it answers; by default it is ignored.
    virtual void intersect_chunk(std::span<const Ray> rays, std::span<Hit> hits, TraceCounters* counters,
                                 Coherence /*coherence*/) const {
        intersect(rays, hits, counters);
    }
    virtual void occluded_chunk(std::span<const Ray> rays, std::span<std::uint8_t> flags, TraceCounters* counters,
                                Coherence /*coherence*/) const {
        occluded(rays, flags, counters);
    }
    virtual MemoryReport memory() const = 0;
    virtual CounterSupport counter_support() const { return {}; }
    /// True for a structure that answers any-hit queries approximately and refuses closest hit
    /// (the harness never asks it one; verify reports its error instead of mismatches).
    virtual bool approximate() const { return false; }

    /// Structures that follow moving primitives instead of a rebuild (`lsbench update`):
    /// remove() is called while the scene still holds the primitives' old geometry, insert()
    /// once it holds the new one. Others throw std::logic_error.
    virtual bool updatable() const { return false; }
    virtual void remove(std::span<const std::uint32_t> /*prims*/) { throw std::logic_error(spec() + " does not update"); }
    virtual void insert(std::span<const std::uint32_t> /*prims*/) { throw std::logic_error(spec() + " does not update"); }
    /// Counts that describe the built structure (inner nodes, leaves, ...), for `lsbench stats`.
    virtual std::vector<std::pair<std::string, std::uint64_t>> shape() const { return {}; }
    /// How the structure was built beyond its parameters, as "key=value,..." for the results'
    /// accel_settings column (Embree: ISA, build quality, scene flags, threads, version); empty
    /// when there is nothing to add. Valid after build().
    virtual std::string settings() const { return {}; }
};

}  // namespace lsb
