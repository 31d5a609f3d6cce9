#pragma once
/// The single-ray walk of the N-tree (ntree_traversal.h says what it does), as a template the
/// packet walk (ntree_packet.h) also runs, for a ray on its own below a node the packet enters.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

#include "core/leaf_loop.h"
#include "linespace/cell_expansion.h"
#include "linespace/expansion_jump.h"
#include "linespace/ntree_traversal.h"
#include "linespace/shaft.h"

namespace lsb::ntree_walk {

constexpr float kInf = std::numeric_limits<float>::infinity();

/// Where a ray's line enters and leaves a node's box, and through which slab axes: the slab
/// test of the walk's entry (and of the packet walk's line-space lookup, which must ask the
/// same shaft). A parallel axis (step 0) is skipped; without one, the test runs without
/// branches: with a finite 1/d the lower plane's t is the smaller one when d > 0 and the
/// larger when d < 0 (rounding is monotone).
struct LineClip {
    float in, out;
    int axis_in, axis_out;
};

// Forced inline: as a call, the single-ray walk's entry measured 3-4 % slower (bunny).
[[gnu::always_inline]] inline LineClip clip_line(const NTreeNode& node, const Vec3& org, const Vec3& inv_dir,
                                                 const int* step, bool any_parallel) {
    LineClip c{-kInf, kInf, 0, 0};
    if (!any_parallel) {
        float t_near[3], t_far[3];
        for (int a = 0; a < 3; ++a) {
            const float t_lo = (node.lo[a] - org[a]) * inv_dir[a];
            const float t_hi = (node.hi[a] - org[a]) * inv_dir[a];
            t_near[a] = std::min(t_lo, t_hi);
            t_far[a] = std::max(t_lo, t_hi);
        }
        c.in = t_near[0];
        c.out = t_far[0];
        for (int a = 1; a < 3; ++a) {
            c.axis_in = t_near[a] > c.in ? a : c.axis_in;
            c.in = std::max(c.in, t_near[a]);
            c.axis_out = t_far[a] < c.out ? a : c.axis_out;
            c.out = std::min(c.out, t_far[a]);
        }
        return c;
    }
    for (int a = 0; a < 3; ++a) {
        if (step[a] == 0) continue;
        float t_lo = (node.lo[a] - org[a]) * inv_dir[a];
        float t_hi = (node.hi[a] - org[a]) * inv_dir[a];
        if (step[a] < 0) std::swap(t_lo, t_hi);
        if (t_lo > c.in) c.in = t_lo, c.axis_in = a;
        if (t_hi < c.out) c.out = t_hi, c.axis_out = a;
    }
    return c;
}

/// The 3D-DDA over one inner node's child grid (Algorithm 1, line 7). The crossing of the
/// plane k of axis a is t_base[a] + k * t_delta[a], evaluated afresh at every step (no
/// accumulated rounding); a parallel axis has t_base = inf and t_delta = 0.
struct Walk {
    const OccupancyWord* occupancy;
    std::uint32_t first_child;
    std::uint32_t index;  ///< cell_index of `cell`
    int cell[3];
    float t_next[3];  ///< t where the ray leaves the current cell along each axis
    float t_base[3], t_delta[3];
    float t_in;       ///< t where it entered the current cell
    float t_end;      ///< end of the ray's interval in the node
    std::uint32_t depth;  ///< of the node
    // The shaft table's lookups (Mode::kTable only).
    bool lookups;                      ///< allowed in this walk (trusted scale, faces differ)
    bool passed_occupied;              ///< an occupied cell was passed since the last lookup
    std::uint8_t axis_in, axis_out;    ///< slab axes of the line's entry and exit
    float line_in, line_out;           ///< t of the line's entry and exit
    std::uint32_t node;
    const std::uint64_t* shaft_cells;  ///< the table row of the walk's shaft; nullptr until needed
    const ExpansionWord* expansion;    ///< the node's cell boxes (expand=1 only)
    WalkTally tally;  ///< the counting pass's (core/leaf_loop.h)
};

/// Which line space a traversal asks: none (the plain N-tree), the paper's per-node bits, or
/// the shared shaft table.
enum class Mode { kPlain, kPaper, kTable };

/// The changing part of a Walk as scalars, so that the step loop keeps it in registers
/// instead of storing and reloading the stack entry at every cell (a store-to-load chain).
/// The same float operations as the Walk's definition: the visited cells and every t are
/// bit for bit those of a walk kept in memory.
struct Cursor {
    std::uint32_t index;
    int c0, c1, c2;
    float n0, n1, n2;  ///< t_next per axis
    float t_in;

    explicit Cursor(const Walk& w)
        : index(w.index), c0(w.cell[0]), c1(w.cell[1]), c2(w.cell[2]), n0(w.t_next[0]), n1(w.t_next[1]),
          n2(w.t_next[2]), t_in(w.t_in) {}

    void store(Walk& w) const {
        w.index = index;
        w.cell[0] = c0, w.cell[1] = c1, w.cell[2] = c2;
        w.t_next[0] = n0, w.t_next[1] = n1, w.t_next[2] = n2;
        w.t_in = t_in;
    }

    int coord(int axis) const { return axis == 0 ? c0 : (axis == 1 ? c1 : c2); }

    /// The t where the ray leaves cell c of axis a: the walk's one formula for a crossing.
    template <class Frame>
    static float crossing(const Walk& w, const Frame& ray, int a, int c) {
        return w.t_base[a] + float(ray.far_plane(a, c)) * w.t_delta[a];
    }

    /// Steps to the next cell across the nearest crossing (the first axis on ties) and
    /// returns the t of that crossing.
    template <class Frame>
    float step(const Walk& w, const Frame& ray) {
        // The next cell and its far crossing along every axis, computed while the axis is
        // chosen (they do not depend on it), then selected: a short dependency chain.
        const int x = c0 + ray.step[0], y = c1 + ray.step[1], z = c2 + ray.step[2];
        const float after_x = crossing(w, ray, 0, x), after_y = crossing(w, ray, 1, y), after_z = crossing(w, ray, 2, z);
        const bool x_first = n0 <= n1, y_before_z = n1 <= n2;
        const bool ax = x_first & (n0 <= n2), ay = !x_first & y_before_z, az = !ax & !ay;
        const float t_out = ax ? n0 : (ay ? n1 : n2);
        index += std::uint32_t(ax ? ray.index_step[0] : (ay ? ray.index_step[1] : ray.index_step[2]));
        next_ = ax ? x : (ay ? y : z);
        c0 = ax ? x : c0;
        c1 = ay ? y : c1;
        c2 = az ? z : c2;
        // Only read when the walk goes on (inside()): the crossing after the next cell's.
        n0 = ax ? after_x : n0;
        n1 = ay ? after_y : n1;
        n2 = az ? after_z : n2;
        t_in = t_out;
        return t_out;
    }
    /// Cell expansion: from an empty cell whose all-empty box reaches ext(a) cells further
    /// along each axis the ray moves (`word`, masked to those extents), goes to the state the
    /// step loop reaches when it leaves the box, and returns the t of that crossing. The step
    /// loop takes the crossings in the order of (t, axis); the box is left at the first of its
    /// far planes' crossings in that order, and along every other axis the walk has by then
    /// taken exactly the crossings before it (DESIGN.md, "Cell expansion").
    template <class Frame>
    float jump(const Walk& w, const Frame& ray, ExpansionWord word) {
        // A parallel axis has extent 0 (masked) and t_base = inf: its crossings are inf.
        const int e0 = int((word >> ray.far_shift[0]) & 15u), e1 = int((word >> ray.far_shift[1]) & 15u),
                  e2 = int((word >> ray.far_shift[2]) & 15u);
        const float x0 = crossing(w, ray, 0, c0 + ray.step[0] * e0), x1 = crossing(w, ray, 1, c1 + ray.step[1] * e1),
                    x2 = crossing(w, ray, 2, c2 + ray.step[2] * e2);
        // The exit axis, the first on ties, chosen without branches as in step().
        const bool x_first = x0 <= x1, y_before_z = x1 <= x2;
        const bool ax = x_first & (x0 <= x2), ay = !x_first & y_before_z, az = !ax & !ay;
        const float t_out = ax ? x0 : (ay ? x1 : x2);
        // Every axis takes its crossings keyed up to the exit's: t below it, or equal on an axis
        // up to the exit's (the exit axis thus takes all of its ext + 1).
        const int m0 = crossings_before(w.t_base[0], w.t_delta[0], ray.far_plane(0, c0), ray.step[0], e0, t_out, true);
        const int m1 = crossings_before(w.t_base[1], w.t_delta[1], ray.far_plane(1, c1), ray.step[1], e1, t_out, !ax);
        const int m2 = crossings_before(w.t_base[2], w.t_delta[2], ray.far_plane(2, c2), ray.step[2], e2, t_out, az);
        c0 += ray.step[0] * m0, c1 += ray.step[1] * m1, c2 += ray.step[2] * m2;
        n0 = crossing(w, ray, 0, c0), n1 = crossing(w, ray, 1, c1), n2 = crossing(w, ray, 2, c2);
        index += std::uint32_t(m0 * ray.index_step[0] + m1 * ray.index_step[1] + m2 * ray.index_step[2]);
        next_ = ax ? c0 : (ay ? c1 : c2);
        t_in = t_out;
        return t_out;
    }

    /// Whether the cell stepped into is still in the node.
    bool inside(int n) const { return std::uint32_t(next_) < std::uint32_t(n); }

private:
    int next_ = 0;  ///< the stepped coordinate of the new cell
};

/// Per-ray constants of the walk.
struct RayFrame {
    Vec3 org, dir, inv_dir;
    int step[3];
    int far_offset[3];     ///< the far plane of child c along axis a is c + far_offset[a]
    int index_step[3];     ///< change of cell_index for a step along each axis
    int far_shift[3];      ///< expansion_shift of the extent toward the ray's direction
    ExpansionWord extent_mask = 0;  ///< the extents the ray can use: toward it, non-parallel axes
    ExpansionWord expand_mask = 0;  ///< of those, the bits of extents >= 2: where a jump pays
    bool any_parallel;     ///< a direction component is zero
    float tnear, tfar;
    float scale;  ///< |origin| + |root box|, max norm: the scale of its float errors

    explicit RayFrame(const Ray& r, const NTree& tree)
        : org(r.org), dir(r.dir), inv_dir(1.0f / r.dir.x, 1.0f / r.dir.y, 1.0f / r.dir.z), tnear(r.tnear),
          tfar(r.tfar), scale(max_component(abs(r.org)) + tree.root_max_abs) {
        const int stride[3] = {1, tree.n, tree.n * tree.n};
        // A component below 2^-40 of the largest walks as parallel: across the root box it moves
        // the ray by less than 2^-40 of the box, far below the binning margin, while its 1/d
        // (infinite for a subnormal) would make the crossings inf - inf (DESIGN.md, "The supported range").
        const float negligible = negligible_component(r.dir);
        for (int a = 0; a < 3; ++a) {
            step[a] = std::fabs(r.dir[a]) <= negligible ? 0 : (r.dir[a] > 0.0f ? 1 : -1);
            far_offset[a] = step[a] > 0 ? 1 : 0;
            index_step[a] = step[a] * stride[a];
            far_shift[a] = expansion_shift(a, step[a]);
            if (step[a] != 0) {
                extent_mask |= ExpansionWord(15) << far_shift[a];
                expand_mask |= ExpansionWord(14) << far_shift[a];  // an extent of 2..15
            }
        }
        any_parallel = step[0] == 0 || step[1] == 0 || step[2] == 0;
    }

    /// The far plane of child c along axis a: c + 1 for a positive direction, c otherwise.
    int far_plane(int a, int c) const { return c + far_offset[a]; }

    /// The in-face patch (shaft.h) of the point at t of the line on the table's coarser M x M
    /// grid of the face: U * m + V.
    std::uint32_t coarse_patch_at(const NTreeNode& node, int n, int face, float t, const std::uint8_t* coarse, int m) const {
        const std::uint32_t fine = patch_of_point(n, face, org, dir, t, node.lo, node.inv_cell);
        return std::uint32_t(coarse[fine / std::uint32_t(n)]) * std::uint32_t(m) + coarse[fine % std::uint32_t(n)];
    }
};

/// One ray's walk down the tree; `leaves` (core/leaf_loop.h) tests the leaves it reaches.
template <Mode kMode, bool kDense, bool kExpand, class Leaves>
class Traversal {
public:
    static constexpr bool kCount = Leaves::kCounting;

    Traversal(const NTreeView& view, const Ray& ray, Leaves& leaves, TraceCounters& counters)
        : tree_(*view.tree), ls_(view.line_spaces), table_(view.table), expansion_(view.expansion),
          approx_(view.approx_depth), ray_(ray, tree_),
          leaves_(leaves), counters_(counters) {
        if constexpr (kMode == Mode::kTable)
            for (int a = 0; a < 3; ++a) ahead_[a] = table_->ahead_of(a, ray_.step[a] < 0 ? 1 : 0, 0);
    }

    /// Walks until `leaves` says stop or the ray leaves the tree; from inner node `root` on,
    /// the subtree's walk (the packet walk hands a ray a child node it enters).
    void run(std::uint32_t root = 0) {
        if (tree_.empty() || !enter(root)) return;
        while (depth_ > 0) {
            // The walk on top of the stack, its changing state in locals (registers) while it
            // steps; written back only when a child is entered above it.
            Walk& w = stack_[depth_ - 1];
            Cursor c(w);
            while (true) {
                // Closest hit: everything before t_in is tested.
                if constexpr (!Leaves::kAnyHit)
                    if (leaves_.best_t() <= c.t_in) return;
                if constexpr (kCount) ++counters_.node_visits;
                const std::uint32_t cell = c.index;
                const float t_cell_in = c.t_in;
                // A dense tree reads the cell's record to learn it is empty (the paper's layout);
                // the sparse one tests its occupancy bit.
                NTreeChild record{0, 0};
                if constexpr (kDense) record = tree_.children[w.first_child + cell];
                const bool occupied = kDense ? record.count != 0 : NTree::is_occupied(w.occupancy, cell);
                if constexpr (kCount) count_cell(w, cell, occupied);
                if constexpr (kMode == Mode::kTable) {
                    // Leaving a non-empty cell: ask the table about the rest of this walk.
                    if (w.passed_occupied && !occupied) {
                        w.passed_occupied = false;
                        if (rest_is_empty(w, c.c0, c.c1, c.c2)) {
                            end_walk(w);
                            break;
                        }
                    }
                    if (occupied) w.passed_occupied = w.lookups;
                }
                const std::uint32_t slot =
                    kDense || !occupied ? 0 : w.first_child + NTree::rank_of(w.occupancy, cell);
                // Step the walk first, so that an entered child resumes it at the next cell.
                const float t_out = advance(w, c, cell, occupied);
                const bool walking = c.inside(tree_.n) && t_out <= w.t_end;
                if (!walking) end_walk(w);
                if (!occupied) {  // Algorithm 1, line 8: empty children are never entered
                    if (walking) continue;
                    break;
                }
                const NTreeChild child = kDense ? record : tree_.children[slot];
                if (child.count == kInnerChild) {
                    if (walking) c.store(w);
                    enter(child.first);  // on top of w, or in its place once it has ended
                    if constexpr (Leaves::kAnyHit && kMode == Mode::kPaper)
                        if (blocked_) return leaves_.mark_occluded();
                    break;
                }
                if constexpr (Leaves::kAnyHit && kMode == Mode::kPaper) {
                    // Approximate: a non-empty leaf below depth approx that the segment crosses
                    // from face to face blocks it.
                    if (approx_ > 0 && int(w.depth) + 1 >= approx_ && t_cell_in > ray_.tnear && t_out < ray_.tfar)
                        return leaves_.mark_occluded();
                }
                if (leaves_(child.first, child.count, t_out)) return;
                if (!walking) break;
            }
        }
    }

private:
    /// Counting pass: a cell of walk w is stepped; the lines that say whether it is empty, and
    /// where a non-empty one's record is, are read.
    void count_cell(Walk& w, std::uint32_t cell, bool occupied) {
        w.tally.step(occupied);
        counters_.empty_cells += !occupied;
        if constexpr (kDense) leaves_.touch(&tree_.children[w.first_child + cell], sizeof(NTreeChild));
        else leaves_.touch(&w.occupancy[cell >> 6], sizeof(OccupancyWord));
        if (!kDense && occupied)
            leaves_.touch(&tree_.children[w.first_child + NTree::rank_of(w.occupancy, cell)], sizeof(NTreeChild));
    }

    /// Steps the walk out of `cell`; with cell expansion, an empty cell whose box reaches two
    /// or more cells ahead of the ray along some axis jumps to the box's exit (a jump costs
    /// several steps: a shorter one does not pay). Returns the t of the crossing.
    float advance(const Walk& w, Cursor& c, std::uint32_t cell, bool occupied) {
        if constexpr (kExpand) {
            const ExpansionWord word = occupied ? 0 : w.expansion[cell];
            const bool pays = (word & ray_.expand_mask) != 0;
            if constexpr (kCount) count_jump(w, cell, occupied, pays);
            return pays ? c.jump(w, ray_, word & ray_.extent_mask) : c.step(w, ray_);
        } else {
            return c.step(w, ray_);
        }
    }

    /// Counting pass: an empty cell's box is read; a jump stands for one cell of the walk.
    void count_jump(const Walk& w, std::uint32_t cell, bool occupied, bool jumps) {
        if (occupied) return;
        leaves_.touch(&w.expansion[cell], sizeof(ExpansionWord));
        counters_.expansion_jumps += jumps;
    }

    /// Pops the walk on top, w; the counting pass tallies what a perfect skip would have saved
    /// of it: all of it when it met nothing, else the empty cells after its last non-empty one.
    void end_walk(const Walk& w) {
        if constexpr (kCount) w.tally.end(counters_);
        --depth_;
    }

    /// Clips the ray to an inner node, applies the line-space skip and pushes its walk.
    /// Returns false when the node is not walked (missed or skipped).
    // long by design: the hot path of every node entry, read top to bottom (CONTRIBUTING.md, "Code").
    bool enter(std::uint32_t index) {
        const NTreeNode& node = tree_.nodes[index];
        if constexpr (kCount) leaves_.touch(&node, sizeof node);
        // Parallel: inside the closed slab or a miss. Only the root decides this: a child was
        // chosen by its parent's walk, and a ray lying on a split plane may sit an ulp outside
        // the child's rounded box while its hits are in the child.
        if (index == 0 && ray_.any_parallel)
            for (int a = 0; a < 3; ++a)
                if (ray_.step[a] == 0 && (ray_.org[a] < node.lo[a] || ray_.org[a] > node.hi[a])) return false;
        const LineClip line = clip_line(node, ray_.org, ray_.inv_dir, ray_.step, ray_.any_parallel);
        const float line_in = line.in, line_out = line.out;
        const int axis_in = line.axis_in, axis_out = line.axis_out;
        const float t0 = std::max(line_in, ray_.tnear), t1 = std::min(line_out, ray_.tfar);
        if (!(t0 <= t1)) return false;
        if constexpr (kCount) counters_.node_visits += index == 0;  // other nodes count as cells of their parent
        Walk& w = stack_[depth_];
        w.occupancy = tree_.occupancy_of(index);
        w.first_child = node.first_child;
        w.depth = node.depth;
        w.t_in = t0;
        w.t_end = t1;
        for (int a = 0; a < 3; ++a) {
            const float f = (ray_.org[a] + t0 * ray_.dir[a] - node.lo[a]) * node.inv_cell[a];
            w.cell[a] = int(std::clamp(f, 0.0f, float(tree_.n - 1)));
            w.t_base[a] = ray_.step[a] == 0 ? kInf : (node.lo[a] - ray_.org[a]) * ray_.inv_dir[a];
            w.t_delta[a] = ray_.step[a] == 0 ? 0.0f : node.cell[a] * ray_.inv_dir[a];
            w.t_next[a] = w.t_base[a] + float(ray_.far_plane(a, w.cell[a])) * w.t_delta[a];
        }
        w.index = cell_index(tree_.n, w.cell[0], w.cell[1], w.cell[2]);
        w.tally = {};
        if constexpr (kExpand) w.expansion = expansion_->of(index);
        if constexpr (kCount) leaves_.touch(&w.occupancy[w.index >> 6], sizeof(OccupancyWord));
        // When the first cell is non-empty the shaft touches it, so the lookup cannot skip:
        // save it (a ray leaving a surface starts in such a cell at every level).
        const bool first_cell_empty = !NTree::is_occupied(w.occupancy, w.index);
        if constexpr (kMode == Mode::kPaper) {
            // Approximate any-hit: a node at depth >= approx that the segment crosses from face to
            // face is decided by its shaft's bit alone (set: blocked), nothing below it tested.
            const bool decide = Leaves::kAnyHit && approx_ > 0 && int(node.depth) >= approx_ &&
                                line_in > ray_.tnear && line_out < ray_.tfar;
            if ((first_cell_empty || decide) && ray_.scale <= ls_->max_ray_scale[node.depth]) {
                const std::uint64_t* bits = ls_->of(index);  // nullptr: no line space stored here
                if (bits) {
                    if (skip_by_line_space(bits, node, line_in, axis_in, line_out, axis_out)) return false;
                    if (decide) {
                        blocked_ = true;
                        return false;
                    }
                }
            }
        }
        if constexpr (kMode == Mode::kTable) {
            w.lookups = ray_.scale <= table_->max_ray_scale[node.depth] &&
                        face_of(axis_in, ray_.step[axis_in] > 0 ? 0 : 1) != face_of(axis_out, ray_.step[axis_out] > 0 ? 1 : 0);
            w.passed_occupied = false;
            w.axis_in = std::uint8_t(axis_in);
            w.axis_out = std::uint8_t(axis_out);
            w.line_in = line_in;
            w.line_out = line_out;
            w.node = index;
            w.shaft_cells = nullptr;
            if (first_cell_empty && w.lookups && rest_is_empty(w, w.cell[0], w.cell[1], w.cell[2])) return false;
        }
        if constexpr (kCount) counters_.enter_node(int(node.depth));
        ++depth_;
        return true;
    }

    /// Section 3.4: the shaft between the patches of the line's entry and exit points.
    bool skip_by_line_space(const std::uint64_t* bits, const NTreeNode& node, float line_in, int axis_in,
                            float line_out, int axis_out) {
        const int face_in = face_of(axis_in, ray_.step[axis_in] > 0 ? 0 : 1);
        const int face_out = face_of(axis_out, ray_.step[axis_out] > 0 ? 1 : 0);
        if (face_in == face_out) return false;  // a coplanar pair has no shaft: traverse
        const int n = tree_.n;
        const std::uint32_t shaft = shaft_of_segment(n, face_in, line_in, face_out, line_out, ray_.org, ray_.dir,
                                                     node.lo, node.inv_cell);
        if constexpr (kCount) ++counters_.ls_lookups, leaves_.touch(&bits[shaft >> 6], sizeof *bits);
        if (shaft_bit(bits, shaft)) return false;
        if constexpr (kCount) ++counters_.ls_skips;
        return true;
    }

    /// The table's lookup for the rest of a walk from cell (x, y, z): does the hull of the
    /// line's shaft through the node touch a non-empty child among the cells ahead (the
    /// coordinates the rest of the walk can still reach: >= the current one along an axis the
    /// ray goes up or parallel, <= where it goes down)? At the walk's first cell this is the
    /// paper's lookup of the node's shaft, restricted to the part of the node ahead of the ray.
    bool rest_is_empty(Walk& w, int x, int y, int z) {
        if (!w.shaft_cells) {
            const NTreeNode& node = tree_.nodes[w.node];
            const int face_in = face_of(w.axis_in, ray_.step[w.axis_in] > 0 ? 0 : 1);
            const int face_out = face_of(w.axis_out, ray_.step[w.axis_out] > 0 ? 1 : 0);
            const int m = table_->m;
            const std::uint32_t in = ray_.coarse_patch_at(node, tree_.n, face_in, w.line_in, table_->coarse.data(), m);
            const std::uint32_t out = ray_.coarse_patch_at(node, tree_.n, face_out, w.line_out, table_->coarse.data(), m);
            w.shaft_cells = table_->rows.row(shaft_of_faces(m, face_in, in, face_out, out));
        }
        const std::uint32_t words = table_->rows.words_per_row();
        const std::uint64_t* ax = ahead_[0] + std::size_t(x) * words;
        const std::uint64_t* ay = ahead_[1] + std::size_t(y) * words;
        const std::uint64_t* az = ahead_[2] + std::size_t(z) * words;
        if constexpr (kCount) {
            ++counters_.ls_lookups;
            for (const void* row : {(const void*)w.shaft_cells, (const void*)ax, (const void*)ay, (const void*)az})
                leaves_.touch(row, words * sizeof(std::uint64_t));
        }
        std::uint64_t any = 0;
        for (std::uint32_t k = 0; k < words; ++k) any |= w.occupancy[k].bits & w.shaft_cells[k] & ax[k] & ay[k] & az[k];
        if (any) return false;
        if constexpr (kCount) ++counters_.ls_skips;
        return true;
    }

    const NTree& tree_;
    const LineSpaces* ls_;
    const ShaftTable* table_;
    const CellExpansion* expansion_;
    const int approx_;      ///< approximate any-hit from this depth on (0: exact)
    bool blocked_ = false;  ///< an approximate decision said: blocked
    const std::uint64_t* ahead_[3] = {};
    const RayFrame ray_;
    Leaves& leaves_;
    TraceCounters& counters_;
    Walk stack_[kNTreeMaxDepth + 1];
    int depth_ = 0;
};

}  // namespace lsb::ntree_walk
