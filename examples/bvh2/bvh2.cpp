// lsbench-bvh2: lsbench with one more structure, `bvh2[:leaf=L]`, a binned-SAH BVH with two
// children per node, registered through lsbench's public entry point (harness/registry.h).
// Every command of lsbench takes it: verify checks it ray by ray against Embree, bench times it.
//
// It answers exactly as lsbench's own structures do because it tests primitives with the shared
// intersectors (core/primitive.h) under the shared tie rule (core/ray.h). Its boxes only have to
// be conservative: each is padded, and a box is entered up to a relative slack past the ray's
// interval, so rounding in the slab test never drops a primitive the intersector would hit.
#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <numeric>
#include <vector>

#include "core/accel.h"
#include "core/primitive.h"
#include "harness/cli.h"
#include "harness/registry.h"

namespace {

using lsb::Aabb;
using lsb::Vec3;

struct Node {
    Aabb box;
    std::uint32_t first = 0;  ///< inner: index of the left child (the right one follows); leaf: first id
    std::uint32_t count = 0;  ///< 0: inner; else the leaf's primitive count
};

constexpr int kBins = 12;
constexpr int kMaxDepth = 60;  ///< deeper nodes are leaves, however full: the walk's stack holds kMaxDepth + 1
constexpr float kSlack = 0x1p-16f;  ///< relative widening of a box's exit, past the slab test's rounding

float area(const Aabb& b) {
    if (b.is_empty()) return 0.0f;
    const Vec3 e = b.extent();
    return e.x * e.y + e.y * e.z + e.z * e.x;
}

class Bvh2Builder {
public:
    Bvh2Builder(const lsb::Scene& scene, std::uint32_t max_leaf) : max_leaf_(max_leaf) {
        const std::uint32_t n = scene.prim_count();
        ids_.resize(n);
        std::iota(ids_.begin(), ids_.end(), 0u);
        const float pad = scene.bounds.diagonal() * 0x1p-20f;
        for (std::uint32_t p = 0; p < n; ++p) {
            Aabb b = scene.prim_bounds(p);
            b.lo = b.lo - Vec3{pad};
            b.hi = b.hi + Vec3{pad};
            boxes_.push_back(b);
            centers_.push_back(b.center());
        }
    }

    void build(std::vector<Node>& nodes, std::vector<std::uint32_t>& ids) {
        nodes_.push_back({});
        if (!ids_.empty()) split(0, 0, std::uint32_t(ids_.size()), 0);
        nodes = std::move(nodes_);
        ids = std::move(ids_);
    }

private:
    struct Split {
        int axis = -1;
        int bin = 0;  ///< bins [0, bin] go left
        float cost = 0;
    };

    void split(std::uint32_t node, std::uint32_t first, std::uint32_t count, int depth) {
        Aabb box, centers;
        for (std::uint32_t i = first; i < first + count; ++i) {
            box.extend(boxes_[ids_[i]]);
            centers.extend(centers_[ids_[i]]);
        }
        nodes_[node] = {box, first, count};
        if (depth == kMaxDepth) return;
        const Split s = best_split(first, count, centers);
        if (s.axis < 0 || (count <= max_leaf_ && s.cost + area(box) >= float(count) * area(box))) return;
        const auto mid = std::partition(ids_.begin() + first, ids_.begin() + first + count,
                                        [&](std::uint32_t p) { return bin_of(centers_[p], centers, s.axis) <= s.bin; });
        const std::uint32_t left_count = std::uint32_t(mid - (ids_.begin() + first));
        const std::uint32_t left = std::uint32_t(nodes_.size());
        nodes_.resize(nodes_.size() + 2);
        nodes_[node].first = left;
        nodes_[node].count = 0;
        split(left, first, left_count, depth + 1);
        split(left + 1, first + left_count, count - left_count, depth + 1);
    }

    static int bin_of(Vec3 c, const Aabb& centers, int axis) {
        const float lo = centers.lo[axis], extent = centers.hi[axis] - lo;
        return std::min(kBins - 1, int(float(kBins) * (c[axis] - lo) / extent));
    }

    /// The cheapest of the kBins - 1 planes on each axis by the surface-area cost
    /// (traversal cost 1 against one primitive test per primitive, in units of area).
    Split best_split(std::uint32_t first, std::uint32_t count, const Aabb& centers) const {
        Split best{-1, 0, INFINITY};
        for (int axis = 0; axis < 3; ++axis) {
            if (!(centers.hi[axis] > centers.lo[axis])) continue;
            std::array<Aabb, kBins> bins{};
            std::array<std::uint32_t, kBins> counts{};
            for (std::uint32_t i = first; i < first + count; ++i) {
                const int b = bin_of(centers_[ids_[i]], centers, axis);
                bins[b].extend(boxes_[ids_[i]]);
                ++counts[b];
            }
            std::array<float, kBins> right_cost{};
            Aabb right;
            std::uint32_t right_count = 0;
            for (int b = kBins - 1; b > 0; --b) {
                right.extend(bins[b]);
                right_count += counts[b];
                right_cost[b] = area(right) * float(right_count);
            }
            Aabb left;
            std::uint32_t left_count = 0;
            for (int b = 0; b < kBins - 1; ++b) {
                left.extend(bins[b]);
                left_count += counts[b];
                const float cost = area(left) * float(left_count) + right_cost[b + 1];
                if (left_count > 0 && left_count < count && cost < best.cost) best = {axis, b, cost};
            }
        }
        return best;
    }

    std::uint32_t max_leaf_;
    std::vector<std::uint32_t> ids_;
    std::vector<Aabb> boxes_;
    std::vector<Vec3> centers_;
    std::vector<Node> nodes_;
};

/// The ray a walk computes boxes from: the prepared ray's frame, with the direction components
/// the intersectors count as 0 set to 0 (core/ray.h, negligible_component).
struct BoxRay {
    Vec3 org, inv_dir;
    explicit BoxRay(const lsb::Ray& frame) : org(frame.org) {
        const float tiny = lsb::negligible_component(frame.dir);
        for (int a = 0; a < 3; ++a) {
            const float d = std::fabs(frame.dir[a]) <= tiny ? 0.0f : frame.dir[a];
            inv_dir[a] = 1.0f / d;  // +-inf for 0: the slab is all or nothing
        }
    }
    /// Entry t of the box within [t0, t1], or +inf when the ray misses it.
    float enter(const Aabb& b, float t0, float t1) const {
        float t_in = t0, t_out = t1;
        for (int a = 0; a < 3; ++a) {
            float ta = (b.lo[a] - org[a]) * inv_dir[a], tb = (b.hi[a] - org[a]) * inv_dir[a];
            if (ta > tb) std::swap(ta, tb);
            t_in = ta > t_in ? ta : t_in;  // NaN (origin on a parallel slab's plane) keeps the bound
            t_out = tb < t_out ? tb : t_out;
        }
        return t_in <= t_out + std::fabs(t_out) * kSlack ? t_in : INFINITY;
    }
};

class Bvh2 final : public lsb::Accel {
public:
    explicit Bvh2(const std::map<std::string, int>& params)
        : spec_(lsb::AccelSpec{"bvh2", params}.canonical()), max_leaf_(std::uint32_t(params.at("leaf"))) {}

    std::string spec() const override { return spec_; }
    void build(const lsb::Scene& scene, const lsb::BuildOptions&) override {
        scene_ = &scene;
        Bvh2Builder(scene, max_leaf_).build(nodes_, ids_);
    }

    void intersect(std::span<const lsb::Ray> rays, std::span<lsb::Hit> hits,
                   lsb::TraceCounters* counters) const override {
        for (std::size_t i = 0; i < rays.size(); ++i) {
            const lsb::PreparedRay pr(*scene_, rays[i]);
            lsb::Hit hit;
            walk(pr, counters, [&](std::uint32_t p) {
                lsb::update_closest(*scene_, p, pr, hit);
                return false;
            }, [&] { return pr.far ? INFINITY : hit.t; });
            hits[i] = hit;
        }
    }

    void occluded(std::span<const lsb::Ray> rays, std::span<std::uint8_t> occluded,
                  lsb::TraceCounters* counters) const override {
        for (std::size_t i = 0; i < rays.size(); ++i) {
            const lsb::PreparedRay pr(*scene_, rays[i]);
            float t;
            occluded[i] = walk(pr, counters, [&](std::uint32_t p) {
                return lsb::intersect_primitive(*scene_, p, pr, pr.ray.tnear, pr.ray.tfar, t);
            }, [] { return INFINITY; });
        }
    }

    lsb::MemoryReport memory() const override {
        return {{{"nodes", nodes_.size() * sizeof(Node)}, {"ids", ids_.size() * sizeof(std::uint32_t)}}};
    }
    lsb::CounterSupport counter_support() const override { return {true, true, false}; }
    std::vector<std::pair<std::string, std::uint64_t>> shape() const override {
        return {{"nodes", nodes_.size()}};
    }

private:
    /// Visits the leaves the ray's frame enters, nearer child first; test(p) true stops the walk
    /// (any hit). In the frame's parameter a box is skipped once it starts past bound() (for a
    /// near ray the ray's own parameter; a far ray prunes by boxes alone).
    template <class Test, class Bound>
    bool walk(const lsb::PreparedRay& pr, lsb::TraceCounters* counters, Test test, Bound bound) const {
        if (pr.misses_scene || ids_.empty()) return false;
        const BoxRay ray(pr.frame);
        const float t0 = pr.frame.tnear, t1 = pr.frame.tfar;
        std::uint32_t stack[kMaxDepth + 1];
        int top = 0;
        if (ray.enter(nodes_[0].box, t0, t1) == INFINITY) return false;
        stack[top++] = 0;
        while (top > 0) {
            const Node& node = nodes_[stack[--top]];
            if (counters) ++counters->node_visits;
            if (node.count > 0) {
                if (counters) counters->prim_tests += node.count;
                for (std::uint32_t i = node.first; i < node.first + node.count; ++i)
                    if (test(ids_[i])) return true;
                continue;
            }
            const float limit = std::min(t1, bound());
            const float tl = ray.enter(nodes_[node.first].box, t0, limit);
            const float tr = ray.enter(nodes_[node.first + 1].box, t0, limit);
            const bool left_first = tl <= tr;
            const float t_far = left_first ? tr : tl, t_near = left_first ? tl : tr;
            if (t_far != INFINITY) stack[top++] = node.first + (left_first ? 1 : 0);
            if (t_near != INFINITY) stack[top++] = node.first + (left_first ? 0 : 1);
        }
        return false;
    }

    std::string spec_;
    std::uint32_t max_leaf_;
    const lsb::Scene* scene_ = nullptr;
    std::vector<Node> nodes_;
    std::vector<std::uint32_t> ids_;
};

}  // namespace

int main(int argc, char** argv) {
    lsb::register_structure("bvh2", "binned-SAH BVH2 built outside lsbench (examples/bvh2)",
                            {{"leaf", 1, 16, 4, "largest leaf; smaller nodes split where the SAH says it pays"}},
                            [](const std::map<std::string, int>& p) { return std::make_unique<Bvh2>(p); });
    return lsb::lsbench_main(argc, argv);
}
