// lsbench-cgal-tracer: an exact tracer that is not lsbench's, on CGAL's AABB tree with exact
// predicates (Exact_predicates_inexact_constructions_kernel). It reads lsbench's ray batches and
// writes hit files (HARNESS.md, "Hit files") for `lsbench check` to compare with Embree; nothing
// of lsbench traces here: only its io and rays libraries load the scene and read and write files.
//   usage: lsbench-cgal-tracer SCENE RAY_DIR HIT_DIR      (every batch found in RAY_DIR)
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "core/error.h"
#include "io/scene_loader.h"
#include "rays/batch_file.h"
#include "rays/hit_file.h"

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Vector = K::Vector_3;
using Triangles = std::vector<K::Triangle_3>;
using Primitive = CGAL::AABB_triangle_primitive<K, Triangles::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;

constexpr float kInf = std::numeric_limits<float>::infinity();

/// The scene's triangles that have an area, in CGAL's tree, and their ids in the scene (file
/// order). CGAL's intersection tests require non-degenerate triangles; a zero-area one can never
/// be hit (its closed set has no interior a ray could cross alone), so it is left out.
class CgalScene {
public:
    explicit CgalScene(const lsb::Scene& scene) {
        for (std::uint32_t i = 0; i < scene.triangle_count(); ++i) {
            const lsb::Triangle& t = scene.triangles[i];
            const K::Triangle_3 tri(point(t.a), point(t.b), point(t.c));
            if (tri.is_degenerate()) {  // exact: collinear vertices
                left_out_.push_back(i);
                continue;
            }
            triangles_.push_back(tri);
            ids_.push_back(i);
        }
        tree_.insert(triangles_.cbegin(), triangles_.cend());
        tree_.build();
    }
    const Tree& tree() const { return tree_; }
    /// The scene's id of the tree's primitive.
    std::uint32_t scene_id(Triangles::const_iterator it) const { return ids_[std::size_t(it - triangles_.cbegin())]; }
    const std::vector<std::uint32_t>& left_out() const { return left_out_; }
    static Point point(const lsb::Vec3& v) { return Point(v.x, v.y, v.z); }

private:
    Triangles triangles_;
    std::vector<std::uint32_t> ids_;
    std::vector<std::uint32_t> left_out_;
    Tree tree_;
};

/// HARNESS.md, "Scenes": NaN or infinite values, a zero direction, tnear < 0 or tnear > tfar
/// trace as misses.
bool traceable(const lsb::Ray& r) {
    const float v[7] = {r.org.x, r.org.y, r.org.z, r.dir.x, r.dir.y, r.dir.z, r.tnear};
    for (float x : v)
        if (!std::isfinite(x)) return false;
    if (r.dir.x == 0.0f && r.dir.y == 0.0f && r.dir.z == 0.0f) return false;
    return !std::isnan(r.tfar) && r.tnear >= 0.0f && r.tnear <= r.tfar;
}

/// The ray in double: origin o, direction d (exact copies of the floats).
struct DRay {
    double o[3], d[3];
    explicit DRay(const lsb::Ray& r) : o{r.org.x, r.org.y, r.org.z}, d{r.dir.x, r.dir.y, r.dir.z} {}
    Point at(double t) const { return Point(o[0] + t * d[0], o[1] + t * d[1], o[2] + t * d[2]); }
    /// t of the point of the ray's line nearest p: (p - o) . d / (d . d).
    double param(const Point& p) const {
        const double x[3] = {p.x() - o[0], p.y() - o[1], p.z() - o[2]};
        return (x[0] * d[0] + x[1] * d[1] + x[2] * d[2]) / (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    }
    /// CGAL's ray from the point at tnear. Its second point is the origin plus d scaled by a
    /// power of two (exact) to the origin's magnitude, so that the sum cannot round back to it.
    K::Ray_3 from(double tnear) const {
        const Point s = at(tnear);
        const double big = std::max({1.0, std::fabs(s.x()), std::fabs(s.y()), std::fabs(s.z())});
        const double dmax = std::max({std::fabs(d[0]), std::fabs(d[1]), std::fabs(d[2])});
        const double k = std::ldexp(1.0, std::max(0, std::ilogb(big / dmax) + 1));
        return K::Ray_3(s, s + Vector(k * d[0], k * d[1], k * d[2]));
    }
    /// The smaller t of an intersection: a point, or a segment (a ray in the triangle's plane).
    template <class Variant>  // boost::variant<Point_3, Segment_3> in CGAL 5
    double param(const Variant& x) const {
        if (const Point* p = boost::get<Point>(&x)) return param(*p);
        const K::Segment_3& s = boost::get<K::Segment_3>(x);
        return std::min(param(s.source()), param(s.target()));
    }
};

template <class Intersection>
lsb::HitRecord record(const CgalScene& cs, const DRay& ray, const Intersection& x) {
    return {float(ray.param(x.first)), cs.scene_id(x.second)};
}

/// Closest hit in [tnear, tfar]: the first intersection of the ray from tnear, if not past tfar.
lsb::HitRecord closest_hit(const CgalScene& cs, const lsb::Ray& r) {
    const DRay ray(r);
    const auto x = cs.tree().first_intersection(ray.from(r.tnear));
    if (!x) return {};
    const lsb::HitRecord h = record(cs, ray, *x);
    return h.t <= r.tfar ? h : lsb::HitRecord{};
}

/// Any hit in [tnear, tfar]: any triangle the segment meets (the ray's when tfar is infinite or
/// the segment too short for CGAL to tell its ends apart), and its t.
lsb::HitRecord any_hit(const CgalScene& cs, const lsb::Ray& r) {
    const DRay ray(r);
    const Point s = ray.at(r.tnear), e = ray.at(r.tfar);
    if (std::isinf(r.tfar) || s == e) return closest_hit(cs, r);
    const auto x = cs.tree().any_intersection(K::Segment_3(s, e));
    return x ? record(cs, ray, *x) : lsb::HitRecord{};
}

std::vector<lsb::HitRecord> trace(const CgalScene& cs, const lsb::RayBatch& batch) {
    const bool any = lsb::is_any_hit(batch.kind);
    std::vector<lsb::HitRecord> hits(batch.rays.size());
    for (std::size_t i = 0; i < hits.size(); ++i) {
        const lsb::Ray& r = batch.rays[i];
        if (traceable(r)) hits[i] = any ? any_hit(cs, r) : closest_hit(cs, r);
    }
    return hits;
}

int run(const std::string& scene_arg, const std::string& ray_dir, const std::string& hit_dir) {
    const lsb::Scene scene = lsb::load_scene(scene_arg);
    if (scene.sphere_count() > 0)
        throw lsb::InputError("scene '" + scene_arg + "' has spheres; this tracer knows triangles only");
    const CgalScene cs(scene);
    std::printf("cgal_tracer %s: %u triangles, %zu degenerate left out", scene_arg.c_str(), scene.triangle_count(),
                cs.left_out().size());
    for (std::size_t i = 0; i < std::min<std::size_t>(cs.left_out().size(), 5); ++i)
        std::printf("%s%u", i == 0 ? " (ids " : ", ", cs.left_out()[i]);
    std::printf("%s\n", cs.left_out().empty() ? "" : cs.left_out().size() > 5 ? ", ...)" : ")");
    std::filesystem::create_directories(hit_dir);
    int traced = 0;
    for (lsb::BatchKind kind : lsb::all_batch_kinds()) {
        const std::string path = lsb::batch_path(ray_dir, kind);
        if (!std::filesystem::exists(path)) continue;
        const lsb::RayBatch batch = lsb::read_batch(path, scene.hash);
        const std::vector<lsb::HitRecord> hits = trace(cs, batch);
        lsb::write_hits(lsb::hits_path(hit_dir, kind), batch, hits);
        const auto found = std::count_if(hits.begin(), hits.end(), [](const lsb::HitRecord& h) { return h.prim != lsb::kHitMiss; });
        std::printf("cgal_tracer %s: %zu rays, %td %s\n", lsb::batch_name(kind).c_str(), hits.size(), found,
                    lsb::is_any_hit(kind) ? "occluded" : "hits");
        ++traced;
    }
    if (traced == 0) throw lsb::InputError("no ray batch in " + ray_dir);
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 4) {
        std::fprintf(stderr, "usage: %s SCENE RAY_DIR HIT_DIR\n", argv[0]);
        return 2;
    }
    try {
        return run(argv[1], argv[2], argv[3]);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "lsbench-cgal-tracer: %s\n", e.what());
        return 2;
    }
}
