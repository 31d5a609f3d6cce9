#pragma once
/// Packet formation (ntree_packet.h; DESIGN.md, "Packet traversal"): which rays of a group of
/// 8 consecutive rays walk together and along which axis, chosen in lanes before any ray is
/// prepared, and the packet's lanes filled for the walk. A part of ntree_packet.cpp, in an
/// unnamed namespace as it was there (ntree_packet_lanes.h says why).
#include <bit>
#include <cmath>
#include <cstring>

#include "core/ray.h"
#include "core/scene.h"
#include "linespace/ntree_node.h"
#include "linespace/ntree_packet_lanes.h"

namespace lsb::ntree_packet {
namespace {

/// The rays of a group as lanes: what a Ray holds, one vector per field (rays past the group's
/// count copy its first).
struct GroupLanes {
    VF org[3], tnear, dir[3], tfar;
};

GroupLanes transpose(const Ray* rays, int count) {
    static_assert(sizeof(Ray) == 8 * sizeof(float) && W == 8, "a Ray is one row of eight floats");
    GroupLanes g;
#if defined(__AVX2__)
    // The 8 x 8 transpose of the rays' rows (org.xyz, tnear, dir.xyz, tfar) into columns.
    __m256 r[W];
    for (int l = 0; l < W; ++l) r[l] = _mm256_loadu_ps(&rays[l < count ? l : 0].org.x);
    __m256 t[W], u[W];
    for (int i = 0; i < W; i += 2) t[i] = _mm256_unpacklo_ps(r[i], r[i + 1]), t[i + 1] = _mm256_unpackhi_ps(r[i], r[i + 1]);
    for (int i = 0; i < W; i += 4)
        for (int j = 0; j < 2; ++j) {
            u[i + j] = _mm256_shuffle_ps(t[i + j], t[i + j + 2], 0x44);
            u[i + j + 2] = _mm256_shuffle_ps(t[i + j], t[i + j + 2], 0xee);
        }
    // u[0], u[2], u[1], u[3] hold fields 0, 1, 2, 3 of rays 0-3 in their low halves and fields
    // 4, 5, 6, 7 in their high halves; u[4..7] the same of rays 4-7, joined by the last step.
    const int order[4] = {0, 2, 1, 3};
    VF col[W];
    for (int f = 0; f < 4; ++f) {
        col[f] = VF(_mm256_permute2f128_ps(u[order[f]], u[order[f] + 4], 0x20));
        col[f + 4] = VF(_mm256_permute2f128_ps(u[order[f]], u[order[f] + 4], 0x31));
    }
#else
    VF col[W];
    for (int l = 0; l < W; ++l) {
        float f[W];
        std::memcpy(f, &rays[l < count ? l : 0], sizeof f);
        for (int k = 0; k < W; ++k) col[k][l] = f[k];
    }
#endif
    for (int a = 0; a < 3; ++a) g.org[a] = col[a], g.dir[a] = col[4 + a];
    g.tnear = col[3];
    g.tfar = col[7];
    return g;
}

/// Which rays of a group of `count` walk together (bit i: ray i); 0 when fewer than
/// kPacketMinRays can. They must be near, start within one root cell of a reference ray (max
/// norm) and point within kPacketCone of it, with the sign of its major axis along it. The
/// reference is the one of the first three candidates that gathers the most (a group of shadow
/// rays to several lights takes the rays to one of them); a reference that gathers only itself
/// ends the search (an incoherent group). In lanes, on the rays before any is
/// prepared, so that an incoherent group costs little more than its single-ray walk.
Mask choose_lanes(const Scene& scene, const NTree& tree, const GroupLanes& g, int count, int& major, int& sign) {
    const float reach = max_component(tree.root_box.extent()) / float(tree.n);
    const Mask valid = (Mask(1) << count) - 1u;
    const Mask near = valid & lanes_of(max_abs(g.org) <= scene.far_rays.threshold());
    const VF dd = g.dir[0] * g.dir[0] + g.dir[1] * g.dir[1] + g.dir[2] * g.dir[2];
    const VF negligible = max_abs(g.dir) * 0x1p-40f;
    Mask best = 0, tried = 0;
    bool lonely = false;
    for (int attempt = 0; attempt < 3 && !lonely; ++attempt) {
        const Mask candidates = near & ~tried & ~best;
        if (std::popcount(candidates) < kPacketMinRays) break;
        const int ref = std::countr_zero(candidates);
        tried |= Mask(1) << ref;
        const float e[3] = {g.dir[0][ref], g.dir[1][ref], g.dir[2][ref]};
        const float ae[3] = {std::fabs(e[0]), std::fabs(e[1]), std::fabs(e[2])};
        const int axis = ae[0] >= ae[1] && ae[0] >= ae[2] ? 0 : (ae[1] >= ae[2] ? 1 : 2);
        const bool up = e[axis] > 0.0f;
        const float ee = e[0] * e[0] + e[1] * e[1] + e[2] * e[2];
        const VF de = g.dir[0] * e[0] + g.dir[1] * e[1] + g.dir[2] * e[2];
        const VF d_axis = g.dir[axis];
        const VI along = (vabs(d_axis) > negligible) & (up ? d_axis > 0.0f : d_axis <= 0.0f);
        const VF gap = vmax(vabs(g.org[0] - g.org[0][ref]),
                            vmax(vabs(g.org[1] - g.org[1][ref]), vabs(g.org[2] - g.org[2][ref])));
        const VI cone = (de > 0.0f) & (de * de >= (kPacketCone * kPacketCone) * dd * ee);
        const Mask lanes = near & lanes_of(along & (gap <= reach) & cone);
        lonely = std::popcount(lanes) <= 1;
        if (std::popcount(lanes) > std::popcount(best)) best = lanes, major = axis, sign = up ? 1 : -1;
    }
    return std::popcount(best) < kPacketMinRays ? 0 : best;
}

/// The packet's lanes from the group's (the lanes outside `lanes` copy a walked one).
void fill_packet(const NTree& tree, const GroupLanes& g, Mask lanes, PacketRays& p) {
    const int any = std::countr_zero(lanes);
    const VI walked = vector_of(lanes);
    const auto keep = [&](VF v) { return walked ? v : VF{} + v[any]; };
    const VF negligible = max_abs(g.dir) * 0x1p-40f;
    VF org[3];
    for (int a = 0; a < 3; ++a) {
        org[a] = keep(g.org[a]);
        const VF d = keep(g.dir[a]);
        const VI parallel = vabs(d) <= keep(negligible);
        const VF inv = 1.0f / d;
        const VF zero = VF{};
        std::memcpy(p.org[a], &org[a], sizeof(VF));
        const VF dir = parallel ? zero : d, walk_inv = parallel ? zero : inv;  // walk_inv unused where parallel
        std::memcpy(p.dir[a], &dir, sizeof(VF));
        std::memcpy(p.inv[a], &walk_inv, sizeof(VF));
        std::memcpy(p.parallel[a], &parallel, sizeof(VI));
        std::memcpy(p.line_dir[a], &d, sizeof(VF));
        std::memcpy(p.line_inv[a], &inv, sizeof(VF));
        const VI step = parallel ? VI{} : (d > 0.0f ? VI{} + 1 : VI{} - 1);
        std::memcpy(p.step[a], &step, sizeof(VI));
    }
    const VF tnear = keep(g.tnear), tfar = keep(g.tfar), scale = max_abs(org) + tree.root_max_abs;
    std::memcpy(p.tnear, &tnear, sizeof(VF));
    std::memcpy(p.tfar, &tfar, sizeof(VF));
    std::memcpy(p.scale, &scale, sizeof(VF));
}

/// A group's choice: the rays that walk together and the packet's major axis and sign.
struct Choice {
    Mask lanes = 0;
    int major = 0, sign = 1;
};

}  // namespace
}  // namespace lsb::ntree_packet
