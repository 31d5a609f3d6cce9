#pragma once
/// Patches and shafts of one N-tree node (paper, section 3.2). Each of the 6 faces of the
/// node's box is split into N x N patches; a shaft is an unordered pair of patches on two
/// different faces (same-face pairs are coplanar and omitted), so a node has 15 N^4 shafts,
/// one bit each, packed into 64-bit words. (s, e) and (e, s) share one index.
///
/// Conventions shared by the atlas, the set-up and the traversal:
///   face = 2 * axis + side, side 0 at the box's low coordinate, 1 at the high one;
///   on a face of axis a, u runs along axis (a + 1) % 3 and v along (a + 2) % 3.
#include <algorithm>
#include <cstdint>
#include <utility>

#include "core/vec.h"

namespace lsb {

inline constexpr int kFaceCount = 6;
inline constexpr std::uint32_t kNoShaft = 0xffffffffu;

constexpr int face_of(int axis, int side) { return 2 * axis + side; }
constexpr int face_axis(int face) { return face >> 1; }
constexpr int face_side(int face) { return face & 1; }

constexpr std::uint32_t patch_count(int n) { return 6u * std::uint32_t(n) * std::uint32_t(n); }
constexpr std::uint32_t shaft_count(int n) {
    const std::uint32_t n2 = std::uint32_t(n) * std::uint32_t(n);
    return 15u * n2 * n2;
}

/// Patch (u, v) of `face`, u and v in [0, n).
constexpr std::uint32_t patch_index(int n, int face, int u, int v) {
    return (std::uint32_t(face) * std::uint32_t(n) + std::uint32_t(u)) * std::uint32_t(n) + std::uint32_t(v);
}

struct PatchCoord {
    int face, u, v;
};
constexpr PatchCoord patch_coord(int n, std::uint32_t patch) {
    const std::uint32_t n2 = std::uint32_t(n) * std::uint32_t(n), local = patch % n2;
    return {int(patch / n2), int(local / std::uint32_t(n)), int(local % std::uint32_t(n))};
}

/// Index of the unordered face pair {fa, fb}, fa < fb, in [0, 15): pairs in lexicographic order.
constexpr int face_pair_index(int fa, int fb) { return 5 * fa - fa * (fa - 1) / 2 + (fb - fa - 1); }

/// The shaft between two patches: symmetric, a bijection from the unordered pairs of patches
/// on different faces onto [0, 15 n^4); kNoShaft for two patches of the same face.
/// Layout: face pair, then the patch on the lower face, then the patch on the higher face.
constexpr std::uint32_t shaft_index(int n, std::uint32_t patch_a, std::uint32_t patch_b) {
    const std::uint32_t n2 = std::uint32_t(n) * std::uint32_t(n);
    std::uint32_t fa = patch_a / n2, fb = patch_b / n2;
    if (fa == fb) return kNoShaft;
    if (fa > fb) {
        std::swap(fa, fb);
        std::swap(patch_a, patch_b);
    }
    return (std::uint32_t(face_pair_index(int(fa), int(fb))) * n2 + patch_a % n2) * n2 + patch_b % n2;
}

/// shaft_index of the patch with in-face index local_a = u * n + v of face_a and the one of
/// face_b, without divisions (the traversal's form): the same value, kNoShaft for one face.
constexpr std::uint32_t shaft_of_faces(int n, int face_a, std::uint32_t local_a, int face_b, std::uint32_t local_b) {
    if (face_a == face_b) return kNoShaft;
    if (face_a > face_b) {
        std::swap(face_a, face_b);
        std::swap(local_a, local_b);
    }
    const std::uint32_t n2 = std::uint32_t(n) * std::uint32_t(n);
    return (std::uint32_t(face_pair_index(face_a, face_b)) * n2 + local_a) * n2 + local_b;
}

/// The slice, of a node's n equal slices along one axis, that holds the coordinate x:
/// floor((x - lo) * inv_cell) clamped into [0, n - 1] (clamped first, then truncated, which is
/// the floor of a value >= 0). A coordinate on the boundary of two slices is in the upper one.
inline std::uint32_t slice_of(float x, float lo, float inv_cell, int n) {
    return std::uint32_t(std::clamp((x - lo) * inv_cell, 0.0f, float(n - 1)));
}

/// In-face index u * n + v of the patch of `face` that holds the point org + t dir of a line,
/// clamped into the face (u along axis (a + 1) % 3, v along (a + 2) % 3; the node is lo with
/// cells of 1 / inv_cell). The traversal's form: the point's coordinate along each face axis is
/// org + t dir, evaluated in float.
inline std::uint32_t patch_of_point(int n, int face, Vec3 org, Vec3 dir, float t, Vec3 lo, Vec3 inv_cell) {
    const int a = face_axis(face), b = (a + 1) % 3, c = (a + 2) % 3;
    return slice_of(org[b] + t * dir[b], lo[b], inv_cell[b], n) * std::uint32_t(n) +
           slice_of(org[c] + t * dir[c], lo[c], inv_cell[c], n);
}

/// The shaft of the segment of a line from its point at t_a on face_a to its point at t_b on
/// face_b (section 3.4: the entry and exit of a node); kNoShaft for one face.
inline std::uint32_t shaft_of_segment(int n, int face_a, float t_a, int face_b, float t_b, Vec3 org, Vec3 dir, Vec3 lo,
                                      Vec3 inv_cell) {
    return shaft_of_faces(n, face_a, patch_of_point(n, face_a, org, dir, t_a, lo, inv_cell), face_b,
                          patch_of_point(n, face_b, org, dir, t_b, lo, inv_cell));
}

/// Inverse of shaft_index: the two patches, the one on the lower face first.
constexpr std::pair<std::uint32_t, std::uint32_t> shaft_patches(int n, std::uint32_t shaft) {
    const std::uint32_t n2 = std::uint32_t(n) * std::uint32_t(n);
    const std::uint32_t pair = shaft / (n2 * n2), local = shaft % (n2 * n2);
    int fa = 0;
    while (fa < 4 && face_pair_index(fa + 1, fa + 2) <= int(pair)) ++fa;
    const int fb = int(pair) - face_pair_index(fa, fa + 1) + fa + 1;
    return {std::uint32_t(fa) * n2 + local / n2, std::uint32_t(fb) * n2 + local % n2};
}

/// 64-bit words of one packed line space (or one atlas mask), padded to whole cache lines
/// so that masks can be OR-ed and written by different threads without sharing a line.
constexpr std::uint32_t shaft_words(int n) { return (shaft_count(n) + 511u) / 512u * 8u; }

inline bool shaft_bit(const std::uint64_t* words, std::uint32_t shaft) {
    return (words[shaft >> 6] >> (shaft & 63u)) & 1u;
}
inline void set_shaft_bit(std::uint64_t* words, std::uint32_t shaft) {
    words[shaft >> 6] |= std::uint64_t(1) << (shaft & 63u);
}

}  // namespace lsb
