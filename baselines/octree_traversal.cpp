#include "baselines/octree_traversal.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/leaf_loop.h"
#include "baselines/octree_builder.h"

namespace lsb {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

/// The next-node table of Revelles et al. (2000): the next child after `child` when the ray
/// leaves it through its far plane normal to x, y or z; 8 = it leaves the parent. Indices are in the
/// mirrored frame, where every direction component is >= 0.
constexpr std::uint8_t kNextChild[8][3] = {
    {4, 2, 1}, {5, 3, 8}, {6, 8, 3}, {7, 8, 8}, {8, 6, 5}, {8, 7, 8}, {8, 8, 7}, {8, 8, 8},
};

/// Per axis t of the node's near plane, midplane and far plane in the mirrored frame, and
/// the node's box in the real frame. Every t is computed from its plane, (plane - org) / dir,
/// never averaged from its parents', so the error stays one or two roundings at any depth
/// and the planes are the builder's (octree_child_box). For an axis the ray runs parallel
/// to, t0 = -inf and t1 = +inf.
struct NodeSpan {
    float t0[3], tm[3], t1[3];
    Vec3 lo, hi;
};

struct Frame {
    NodeSpan span;
    std::uint32_t first_child;
    int next;  // mirrored index of the next child to visit, 8 = done
};

/// Ray set-up: a = the mask of negative direction components (Revelles' mirroring). Instead
/// of mirroring the origin about the root's centre, the near and far planes are swapped on
/// those axes: the same parameters, without the rounding of a mirrored origin.
struct OctreeRay {
    Vec3 org, inv;
    int a = 0;
    int parallel = 0;  // axes with an infinite 1/dir: they never cross a plane
};

inline float max3(const float v[3]) { return std::max(v[0], std::max(v[1], v[2])); }
inline float min3(const float v[3]) { return std::min(v[0], std::min(v[1], v[2])); }

/// The midplane parameters of a node; for a parallel axis +inf (the ray runs in the lower
/// half: it never crosses into the upper one) or -inf (it runs in the upper half all along).
inline void set_midplanes(NodeSpan& s, const OctreeRay& r) {
    const Vec3 mid = (s.lo + s.hi) * 0.5f;  // Aabb::center(), as octree_child_box
    for (int k = 0; k < 3; ++k) {
        if (r.parallel & (1 << k)) s.tm[k] = r.org[k] < mid[k] ? kInf : -kInf;
        else s.tm[k] = (mid[k] - r.org[k]) * r.inv[k];
    }
}

/// Revelles' first_node: the entry plane is the one of the largest t0; the first child lies
/// in the upper half of each axis whose midplane is crossed before that entry. tm = -inf (a
/// parallel ray in the upper half) counts as crossed even when the entry itself is -inf,
/// which happens only when every component of the direction is parallel (denormal).
inline int first_child(const NodeSpan& s) {
    const int entry = s.t0[0] > s.t0[1] && s.t0[0] > s.t0[2] ? 0 : (s.t0[1] > s.t0[2] ? 1 : 2);
    const float t_entry = s.t0[entry];
    int child = 0;
    for (int k = 0; k < 3; ++k)
        if (s.tm[k] < t_entry || s.tm[k] == -kInf) child |= kChildBit[k];
    return child;
}

/// Revelles' new_node: leave through the plane of the smallest exit t (his tie order).
inline int next_child(int child, const float t1[3]) {
    const int exit_axis = t1[0] < t1[1] ? (t1[0] < t1[2] ? 0 : 2) : (t1[1] < t1[2] ? 1 : 2);
    return kNextChild[child][exit_axis];
}

/// The span of mirrored child c of a node (real child c ^ a).
inline NodeSpan child_span(const NodeSpan& s, int c, const OctreeRay& r) {
    NodeSpan out;
    for (int k = 0; k < 3; ++k) {
        const bool upper = (c & kChildBit[k]) != 0;
        out.t0[k] = upper ? s.tm[k] : s.t0[k];
        out.t1[k] = upper ? s.t1[k] : s.tm[k];
    }
    const Aabb box = octree_child_box({s.lo, s.hi}, c ^ r.a);
    out.lo = box.lo;
    out.hi = box.hi;
    return out;
}

/// The root's span, or false when the ray's segment misses the root.
bool root_span(const Octree& tree, const Ray& ray, OctreeRay& r, NodeSpan& s) {
    r.org = ray.org;
    s.lo = tree.root.lo;
    s.hi = tree.root.hi;
    for (int k = 0; k < 3; ++k) {
        const float inv = 1.0f / ray.dir[k];
        r.inv[k] = inv;
        if (!std::isfinite(inv)) {
            if (ray.org[k] < s.lo[k] || ray.org[k] > s.hi[k]) return false;
            r.parallel |= 1 << k;
            s.t0[k] = -kInf;
            s.t1[k] = kInf;
        } else if (ray.dir[k] < 0.0f) {
            r.a |= kChildBit[k];
            s.t0[k] = (s.hi[k] - ray.org[k]) * inv;
            s.t1[k] = (s.lo[k] - ray.org[k]) * inv;
        } else {
            s.t0[k] = (s.lo[k] - ray.org[k]) * inv;
            s.t1[k] = (s.hi[k] - ray.org[k]) * inv;
        }
    }
    const float entry = max3(s.t0), exit = min3(s.t1);
    return entry <= exit && exit >= ray.tnear && entry <= ray.tfar;
}

/// Front-to-back walk over the non-empty leaves the ray's segment passes, with an explicit
/// stack (one frame per level) instead of Revelles' recursion. `visit` gets each leaf's ids
/// and its exit t and answers whether to stop. Returns the nodes entered (when kCount); the
/// counting pass adds the walk's parts to `sum` (inner nodes entered by depth, empty leaves met).
template <bool kCount, class Visit>
std::uint64_t walk_octree(const Octree& tree, const Ray& ray, Visit& visit, TraceCounters& sum) {
    OctreeRay r;
    NodeSpan root;
    if (!root_span(tree, ray, r, root)) return 0;
    const OctreeNode& root_node = tree.nodes[0];
    if constexpr (kCount) visit.touch(&root_node, sizeof root_node);
    if (!root_node.is_inner()) {
        if (root_node.is_empty_leaf()) return 0;
        visit(root_node.first, root_node.count, min3(root.t1));
        return 1;
    }

    Frame stack[kMaxOctreeDepth];
    int top = 0;
    stack[0].span = root;
    set_midplanes(stack[0].span, r);
    stack[0].first_child = root_node.first;
    stack[0].next = first_child(stack[0].span);
    std::uint64_t visits = 1;
    if constexpr (kCount) sum.enter_node(0);
    while (top >= 0) {
        Frame& f = stack[top];
        if (f.next == 8) {
            --top;
            continue;
        }
        const int c = f.next;
        const NodeSpan span = child_span(f.span, c, r);
        f.next = next_child(c, span.t1);
        const float t_exit = min3(span.t1);
        if (t_exit < ray.tnear || max3(span.t0) > ray.tfar) continue;
        const OctreeNode& node = tree.nodes[f.first_child + std::uint32_t(c ^ r.a)];
        if constexpr (kCount) visit.touch(&node, sizeof node), sum.empty_cells += node.is_empty_leaf();
        if (node.is_empty_leaf()) continue;  // never entered
        if constexpr (kCount) {
            ++visits;
            if (node.is_inner()) sum.enter_node(top + 1);
        }
        if (!node.is_inner()) {
            if (visit(node.first, node.count, t_exit)) break;
            continue;
        }
        Frame& child = stack[++top];
        child.span = span;
        set_midplanes(child.span, r);
        child.first_child = node.first;
        child.next = first_child(child.span);
    }
    return visits;
}

/// The walk of the shared per-ray loop (core/leaf_loop.h).
template <class Leaves>
void walk(const Octree& tree, const Ray& r, Leaves& leaves, TraceCounters& sum) {
    if (tree.is_empty()) return;
    const std::uint64_t visits = walk_octree<Leaves::kCounting>(tree, r, leaves, sum);
    if constexpr (Leaves::kCounting) sum.node_visits += visits;
}

}  // namespace

void octree_intersect(const Octree& tree, const Scene& scene, std::span<const Ray> rays, std::span<Hit> hits,
                      TraceCounters* counters) {
    trace_closest_hits(scene, tree.leaf_data(), rays, hits, counters,
                       [&](const PreparedRay& pr, auto& leaves, TraceCounters& sum) { walk(tree, pr.ray, leaves, sum); });
}

void octree_occluded(const Octree& tree, const Scene& scene, std::span<const Ray> rays,
                     std::span<std::uint8_t> occluded, TraceCounters* counters) {
    trace_any_hits(scene, tree.leaf_data(), rays, occluded, counters,
                   [&](const PreparedRay& pr, auto& leaves, TraceCounters& sum) { walk(tree, pr.ray, leaves, sum); });
}

}  // namespace lsb
