// libFuzzer target: a dense N-tree and its counting line space updated in place through a
// sequence of moves the input chooses. The input's bytes make a scene (triangles with their own
// corners and spheres, quantized into the unit cube), the tree's N, d and leaf threshold, and
// then, 8 bytes a step, the moved subset (a random one, not a band) and the motion: a
// translation, a rotation about the subset's centre, a scaling or a jitter of single corners.
// After every step the tree must be what a set-up computes for itself (occupancy and bits; the
// counts after the last step), reach the nodes and references a rebuild reaches, stay within 1.3x of a rebuild's
// bytes, and answer probe rays bit for bit as the brute force, closest and any hit. A motion
// that leaves the root box must be refused with InputError; one that leaves the room the root
// box was made for ends the input (a rebuild would have another root box). Anything else is a
// finding.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>
#include <span>
#include <vector>

#include "baselines/bruteforce_accel.h"
#include "core/error.h"
#include "linespace/linespace_builder.h"
#include "linespace/mask_atlas.h"
#include "linespace/ntree_builder.h"
#include "linespace/ntree_traversal.h"
#include "linespace/ntree_update.h"
#include "tests/fuzz/fuzz_check.h"

namespace {

using lsb::Vec3;
constexpr const char* kTarget = "fuzz_update";

/// Reads the input a few bytes at a time; past its end, zeros.
struct Bytes {
    const std::uint8_t* data;
    std::size_t size, at = 0;
    std::uint8_t byte() { return at < size ? data[at++] : 0; }
    float unit() { return float(byte() | byte() << 8) / 65535.0f; }  ///< in [0, 1]
    bool left() const { return at < size; }
};

lsb::Scene make_scene(Bytes& in) {
    lsb::Scene s;
    s.name = "fuzz";
    const int triangles = 2 + in.byte() % 40, spheres = in.byte() % 8;
    for (int t = 0; t < triangles; ++t)
        for (int k = 0; k < 3; ++k) {
            s.indices.push_back(std::uint32_t(s.vertices.size()));
            s.vertices.push_back(Vec3(in.unit(), in.unit(), in.unit()));
        }
    for (int k = 0; k < spheres; ++k) s.spheres.push_back({Vec3(in.unit(), in.unit(), in.unit()), 0.01f + 0.2f * in.unit()});
    s.finalize();
    return s;
}

/// One step's motion of the subset `prims` (triangle corners or sphere centres and radii).
void move(lsb::Scene& s, const std::vector<std::uint32_t>& prims, Bytes& in) {
    const int kind = in.byte() % 4;
    const Vec3 shift((in.unit() - 0.5f) * 0.6f, (in.unit() - 0.5f) * 0.6f, (in.unit() - 0.5f) * 0.6f);
    const float angle = in.unit() * 6.2831853f, scale = 0.25f + 1.5f * in.unit();
    Vec3 centre(0.0f);
    for (const std::uint32_t p : prims) centre = centre + s.prim_bounds(p).center() / float(prims.size());
    auto moved = [&](Vec3 v, std::size_t k) {
        const Vec3 d = v - centre;
        switch (kind) {
            case 0: return v + shift;
            case 1: return centre + Vec3(d.x * std::cos(angle) - d.y * std::sin(angle),
                                         d.x * std::sin(angle) + d.y * std::cos(angle), d.z);
            case 2: return centre + d * scale;
            default: return k % 3 == 0 ? v + shift * 0.1f : v;  // one corner: triangles deform
        }
    };
    for (const std::uint32_t p : prims) {
        if (s.is_sphere(p)) {
            lsb::Sphere& sp = s.spheres[p - s.triangle_count()];
            sp.center = moved(sp.center, 0);
            if (kind == 2) sp.radius *= scale;
        } else {
            for (std::size_t k = 0; k < 3; ++k) s.vertices[s.indices[3 * p + k]] = moved(s.vertices[s.indices[3 * p + k]], k);
        }
    }
    s.finalize();
}

std::vector<lsb::Ray> probe_rays(const lsb::Scene& s, std::uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-0.5f, 1.5f);
    std::vector<lsb::Ray> rays;
    for (int i = 0; i < 96; ++i) {
        const Vec3 a(u(rng), u(rng), u(rng));
        const Vec3 b = i % 2 ? s.prim_bounds(std::uint32_t(rng() % s.prim_count())).center() : Vec3(u(rng), u(rng), u(rng));
        if (!(lsb::length(b - a) > 1e-3f)) continue;
        rays.push_back({a, 0.0f, b - a, i % 3 == 0 ? 1.0f : INFINITY});  // some finite segments
    }
    return rays;
}

struct Reached {
    std::uint64_t inner = 0, refs = 0;
};
Reached reached(const lsb::NTree& t, std::uint32_t node = 0) {
    Reached r{1, 0};
    for (std::uint32_t cell = 0; cell < t.cells_per_node(); ++cell) {
        if (!lsb::NTree::is_occupied(t.occupancy_of(node), cell)) continue;
        const lsb::NTreeChild c = t.children[t.nodes[node].first_child + cell];
        if (c.count == lsb::kInnerChild) {
            const Reached below = reached(t, c.first);
            r.inner += below.inner, r.refs += below.refs;
        } else {
            for (std::uint64_t s = c.first; s < std::uint64_t(c.first) + c.count; ++s) r.refs += t.prim_ids[s] != lsb::kNoHit;
        }
    }
    return r;
}

/// The counts against a fresh set-up's. A fresh count costs most of an input's time under the
/// sanitizers, so it runs once, after the last step: a count that went wrong stays wrong, and
/// check_step's bits catch every count that went wrongly to or from zero at its step.
void check_counts(const lsb::NTree& tree, const lsb::MaskAtlas& atlas, const lsb::LineSpaceCounts& counts) {
    const lsb::LineSpaceCounts fresh(tree, atlas);
    for (std::uint32_t node = 0; node < tree.nodes.size(); ++node)
        for (std::uint32_t shaft = 0; shaft < lsb::shaft_count(tree.n); ++shaft)
            if (fresh.count(node, shaft) != counts.count(node, shaft)) lsb::fuzz::fail(kTarget, "counts differ from a fresh set-up");
}

void check_step(const lsb::NTree& tree, const lsb::Scene& s, const lsb::MaskAtlas& atlas, const lsb::LineSpaces& spaces,
                const lsb::NTreeBuildConfig& config, std::uint32_t seed, bool compare_with_rebuild) {
    if (build_line_spaces(tree, atlas).bits != spaces.bits) lsb::fuzz::fail(kTarget, "bits differ from a fresh set-up");
    if (compare_with_rebuild) {
        const lsb::NTree rebuilt = build_ntree(s, config);
        const Reached now = reached(tree), want = reached(rebuilt);
        if (now.inner != want.inner || now.refs != want.refs) lsb::fuzz::fail(kTarget, "the tree is not a rebuild's shape");
        if (double(tree.bytes()) > 1.3 * double(rebuilt.bytes()) + 4096.0) lsb::fuzz::fail(kTarget, "memory above 1.3x a rebuild");
    }

    const std::vector<lsb::Ray> rays = probe_rays(s, seed);
    std::unique_ptr<lsb::Accel> brute = lsb::make_bruteforce_accel();
    brute->build(s, {1, 0});
    std::vector<lsb::Hit> got(rays.size()), want_hits(rays.size());
    std::vector<std::uint8_t> got_occ(rays.size()), want_occ(rays.size());
    const lsb::NTreeView view{&tree, &s, &spaces, nullptr, 0};
    lsb::ntree_intersect(view, rays, got, nullptr);
    lsb::ntree_occluded(view, rays, got_occ, nullptr);
    brute->intersect(rays, want_hits, nullptr);
    brute->occluded(rays, want_occ, nullptr);
    for (std::size_t i = 0; i < rays.size(); ++i)
        if (got[i].prim != want_hits[i].prim || std::memcmp(&got[i].t, &want_hits[i].t, sizeof(float)) != 0 ||
            got_occ[i] != want_occ[i]) {
            std::fprintf(stderr, "ray %zu: prim %u t %.9g occluded %d, brute force prim %u t %.9g occluded %d\n", i,
                         got[i].prim, got[i].t, got_occ[i], want_hits[i].prim, want_hits[i].t, want_occ[i]);
            lsb::fuzz::fail(kTarget, "the updated tree answered differently from the brute force");
        }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    Bytes in{data, size};
    lsb::NTreeBuildConfig config;
    config.n = 2 + in.byte() % 4;
    // Depth 3 at N = 5 (up to 126 inner nodes of 9,375 counted shafts) took 27 s on one input
    // under the sanitizers, past the 10 s hang limit; N <= 4 at depth 3 takes under 5 s.
    config.max_depth = 1 + in.byte() % (config.n == 5 ? 2 : 3);
    config.max_leaf_prims = 1 + in.byte() % 12;
    config.dense = true;
    lsb::Scene s = make_scene(in);
    config.room = {Vec3(-1.0f), Vec3(2.0f)};  // moves may leave it: refused, then the input ends
    lsb::NTree tree = build_ntree(s, config);
    static const lsb::MaskAtlas atlases[] = {lsb::MaskAtlas(2), lsb::MaskAtlas(3), lsb::MaskAtlas(4), lsb::MaskAtlas(5)};
    const lsb::MaskAtlas& atlas = atlases[config.n - 2];  // set up once: most of an input's time otherwise
    lsb::LineSpaces spaces = build_line_spaces(tree, atlas);
    lsb::LineSpaceCounts counts(tree, atlas);
    lsb::TreeUpdate update{tree, s, &spaces, &counts, &atlas};
    for (int step = 0; step < 12 && in.left(); ++step) {
        std::vector<std::uint32_t> prims;
        const std::uint32_t keep = 1 + in.byte();  // of 256
        std::mt19937 pick(in.byte());
        for (std::uint32_t p = 0; p < s.prim_count(); ++p)
            if (pick() % 256 < keep) prims.push_back(p);
        if (prims.empty()) continue;
        lsb::remove_primitives(update, prims);
        move(s, prims, in);
        try {
            lsb::insert_primitives(update, prims);
        } catch (const lsb::InputError&) {
            return 0;  // left the root box: the structure must be built again
        }
        // Out of the room but within the root box's margin, the tree is kept and must still be
        // exact, while a rebuild would cover the new bounds with another root box and bin
        // everything differently: its shape is no longer the reference, and the input ends.
        const bool in_room = config.room.contains(s.bounds.lo) && config.room.contains(s.bounds.hi);
        check_step(tree, s, atlas, spaces, config, std::uint32_t(step), in_room);
        if (!in_room) return 0;
    }
    check_counts(tree, atlas, counts);
    return 0;
}
