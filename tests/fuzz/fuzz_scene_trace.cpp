// libFuzzer target: the whole path from a scene file to traced rays. The input is a scene file
// (OBJ, or PLY when it starts with "ply"), optionally followed by "\n#rays\n" and rays of seven
// little-endian floats each (origin, direction, tfar). A scene the readers accept is
// finalized, the N-tree and the line space (N, d from the file's length), the grid and the
// octree are built, and a few dozen rays (the input's, rays aimed at its vertices, axis-parallel
// and grazing ones, and the same moved 10,000 scene sizes away) are traced: every structure
// must answer them bit for bit as the brute force does. Refusals are InputErrors; anything
// else (a crash, a sanitizer report, another answer) is a finding, kept by libFuzzer.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "baselines/bruteforce_accel.h"
#include "baselines/grid_accel.h"
#include "baselines/octree_accel.h"
#include "core/error.h"
#include "core/float_range.h"
#include "io/obj_reader.h"
#include "io/ply_reader.h"
#include "linespace/linespace_accel.h"
#include "tests/fuzz/fuzz_check.h"

namespace {

constexpr std::string_view kRaysMarker = "\n#rays\n";
constexpr std::uint32_t kMaxPrims = 512;  ///< larger scenes cost the budget without reaching more code
constexpr std::size_t kMaxInputRays = 16;

/// Rays that reach the places where structures differ: at vertices, along and across the box
/// faces, axis-parallel, grazing, from inside, and far away.
std::vector<lsb::Ray> probe_rays(const lsb::Scene& scene) {
    using lsb::Vec3;
    std::vector<lsb::Ray> rays;
    const lsb::Aabb b = scene.bounds;
    const Vec3 c = b.center(), ext = max(b.extent(), Vec3(1e-3f * std::max(1.0f, max_component(abs(c)))));
    const Vec3 dirs[] = {{1, 0, 0}, {0, -1, 0}, {0, 0, 1}, {1, 1, 0}, {1, -1, 1}, {-0.3f, 0.7f, 0.2f}, {1, 1e-40f, 0}};
    for (std::size_t i = 0; i < scene.vertices.size() && i < 8; ++i) {
        const Vec3 v = scene.vertices[i];
        const Vec3 from = c + Vec3(2.1f, 1.7f, -1.3f) * max_component(ext);
        rays.push_back({from, 0, v - from});
        rays.push_back({v, 0, dirs[i % 7]});
    }
    for (const Vec3& d : dirs) {
        rays.push_back({c - d * (2.0f * max_component(ext)), 0, d});  // through the centre
        rays.push_back({c, 0, d});                                    // from inside
        Vec3 corner = b.lo;
        rays.push_back({corner - d * max_component(ext), 0, d, 3.0f * max_component(ext)});  // a finite segment
    }
    // Coherent packets for packet=8: a camera's 8 x 8 rays toward the box (one tile of
    // packet=64: from a multiple of 64, after copies of the rays before), and a beam down the
    // first vertex's probe direction.
    for (std::size_t i = 0; rays.size() % 64 != 0; ++i) rays.push_back(rays[i]);
    const Vec3 eye = c + Vec3(2.1f, 1.7f, -1.3f) * max_component(ext);
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x) rays.push_back({eye, 0, b.lo + ext * Vec3(float(x) / 7.0f, float(y) / 7.0f, 0.5f) - eye});
    for (int i = 0; i < 16; ++i)
        rays.push_back({b.lo - Vec3(0.1f) * max_component(ext) + Vec3(0, ext.y, ext.z) * (float(i) / 15.0f), 0, dirs[5]});
    const std::size_t near = rays.size();
    for (std::size_t i = 0; i < near; i += 2) {  // the same, 10,000 scene sizes away (far rays)
        lsb::Ray r = rays[i];
        const float len = length(r.dir);
        if (!(len > 0.0f)) continue;
        r.org = r.org - r.dir * (1e4f * max_component(ext) / len);
        rays.push_back(r);
    }
    return rays;
}

/// The input's own rays after the marker, seven floats each.
void append_input_rays(std::string_view tail, std::vector<lsb::Ray>& rays) {
    for (std::size_t k = 0; k + 28 <= tail.size() && k / 28 < kMaxInputRays; k += 28) {
        float f[7];
        std::memcpy(f, tail.data() + k, sizeof f);
        rays.push_back({{f[0], f[1], f[2]}, 0, {f[3], f[4], f[5]}, std::isnan(f[6]) ? INFINITY : std::fabs(f[6])});
    }
}

void expect_same(const lsb::Accel& accel, const lsb::Accel& brute, const std::vector<lsb::Ray>& rays) {
    std::vector<lsb::Hit> got(rays.size()), want(rays.size());
    std::vector<std::uint8_t> got_occ(rays.size()), want_occ(rays.size());
    lsb::TraceCounters counters;
    accel.intersect(rays, got, &counters);
    accel.occluded(rays, got_occ, nullptr);
    brute.intersect(rays, want, nullptr);
    brute.occluded(rays, want_occ, nullptr);
    for (std::size_t i = 0; i < rays.size(); ++i) {
        if (got[i].prim == want[i].prim && std::memcmp(&got[i].t, &want[i].t, sizeof(float)) == 0 &&
            got_occ[i] == want_occ[i])
            continue;
        const lsb::Ray& r = rays[i];
        std::fprintf(stderr, "%s ray %zu org (%.9g %.9g %.9g) dir (%.9g %.9g %.9g) tfar %.9g: prim %u t %.9g occluded %d, "
                     "brute force prim %u t %.9g occluded %d\n",
                     accel.spec().c_str(), i, r.org.x, r.org.y, r.org.z, r.dir.x, r.dir.y, r.dir.z, r.tfar, got[i].prim,
                     got[i].t, got_occ[i], want[i].prim, want[i].t, want_occ[i]);
        lsb::fuzz::fail("fuzz_scene_trace", "a structure answered differently from the brute force");
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view input(reinterpret_cast<const char*>(data), size);
    const std::size_t marker = input.find(kRaysMarker);
    const std::string file(input.substr(0, marker));
    lsb::Scene scene;
    scene.name = "fuzz";
    try {
        lsb::IndexedMesh mesh = file.rfind("ply", 0) == 0 ? lsb::read_ply(file, "fuzz.ply") : lsb::read_obj(file, "fuzz.obj");
        scene.vertices = std::move(mesh.vertices);
        scene.indices = std::move(mesh.indices);
    } catch (const lsb::InputError&) {
        return 0;
    }
    if (scene.indices.size() / 3 > kMaxPrims) return 0;
    try {
        scene.finalize();
    } catch (const std::runtime_error&) {  // the supported range: refused by every command (exit 2)
        return 0;
    }

    std::vector<lsb::Ray> rays = probe_rays(scene);
    if (marker != std::string_view::npos) append_input_rays(input.substr(marker + kRaysMarker.size()), rays);
    // What the commands hand to structures: traceable rays inside the supported range.
    std::erase_if(rays, [](const lsb::Ray& r) { return !lsb::is_traceable(r) || !lsb::ray_in_range(r); });

    const int n = 2 + int(size % 3), d = 1 + int(size / 3 % 3);
    std::unique_ptr<lsb::Accel> brute = lsb::make_bruteforce_accel();
    brute->build(scene, {1, 0});
    lsb::NTreeAccelConfig expand;  // cell expansion on a deep tree of tiny leaves, with the shaft table
    expand.n = n, expand.max_depth = d, expand.max_leaf_prims = 2, expand.expand = true;
    expand.with_linespace = size % 2 == 0, expand.mode = lsb::LineSpaceMode::kTable;
    lsb::NTreeAccelConfig chosen;  // auto=1: N up to 4..6 and the leaves by the cost model, deeper caps
    chosen.n = 4 + int(size % 3), chosen.max_depth = d + 2, chosen.auto_params = true;
    chosen.with_linespace = size % 4 < 2;
    // Packets of 8 or tiles of 64 (one build either way), small leaves, with or without the line
    // space, looked up per ray, per packet or (tiles) once per tile.
    lsb::NTreeAccelConfig packet;
    packet.n = n, packet.max_depth = d + 1, packet.max_leaf_prims = 1 + std::uint32_t(size % 4);
    packet.packet = size / 2 % 2 == 0 ? 8 : 64;
    packet.with_linespace = size % 2 == 1, packet.dense = size % 5 == 0;
    if (packet.with_linespace)
        packet.packet_lookup = lsb::PacketLookup(packet.packet == 64 ? size % 3 : std::size_t(size % 3 != 0));
    const std::unique_ptr<lsb::Accel> structures[] = {lsb::make_ntree_accel(n, d, false), lsb::make_ntree_accel(n, d, true),
                                                      lsb::make_ntree_accel(n, d, true, 2),  // tiny leaves: deep trees
                                                      lsb::make_ntree_accel(expand), lsb::make_ntree_accel(chosen),
                                                      lsb::make_ntree_accel(packet),
                                                      lsb::make_grid_accel(0), lsb::make_octree_accel(6, 2)};
    for (const auto& accel : structures) {
        try {
            accel->build(scene, {1, 256ull << 20});
        } catch (const lsb::InputError&) {  // over the memory budget
            continue;
        }
        expect_same(*accel, *brute, rays);
    }
    return 0;
}
