#include "io/sparse_scene.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/splitmix.h"

namespace lsb {

namespace {

/// Coordinates are integers on a lattice of 2^20 steps per unit: below 2^24, so a coordinate
/// and its scaling by 2^-20 are exact in float, and no float rounding enters the scene.
constexpr std::int64_t kLatticeSide = std::int64_t(1) << 20;
constexpr std::int64_t kBlockSide = kLatticeSide / kSparseBlocksPerAxis;
constexpr float kLatticeStep = 0x1p-20f;

/// The cluster triangle before rotation: equilateral in the z = 0 plane, centred on the origin,
/// circumradius 12612 lattice steps, so its edge (12612 * sqrt(3) = 21845) is 1/3 of a block.
constexpr std::int64_t kCircumradius = 12612;
constexpr std::int64_t kTemplate[3][3] = {{kCircumradius, 0, 0}, {-6306, 10922, 0}, {-6306, -10922, 0}};
/// Rotated, no vertex is further than kCircumradius from the centre along any axis.
constexpr std::int64_t kCentreMargin = kCircumradius + 1;

/// The corner triangles' legs: 2^-16, tiny against a block.
constexpr std::int64_t kCornerLeg = 16;

using LatticePoint = std::array<std::int64_t, 3>;

/// The first `count` ids of a Fisher-Yates shuffle of the blocks, in increasing order: the
/// blocks of a smaller count are a prefix of the shuffle, so among those of a larger one.
std::vector<std::uint32_t> choose_blocks(std::uint32_t count, SplitMix64& rng) {
    std::vector<std::uint32_t> ids(kSparseBlockCount);
    std::iota(ids.begin(), ids.end(), 0u);
    for (std::uint32_t i = 0; i < count; ++i) std::swap(ids[i], ids[i + rng.below(kSparseBlockCount - i)]);
    ids.resize(count);
    std::sort(ids.begin(), ids.end());
    return ids;
}

/// A random rotation as an integer matrix over its divisor: the quaternion (a, b, c, d) drawn
/// uniformly from a 4-ball shell of the integer lattice, so its direction, and the rotation,
/// is close to uniform (Shoemake 1992), the matrix scaled by a^2 + b^2 + c^2 + d^2.
struct IntegerRotation {
    std::int64_t m[3][3];
    std::int64_t divisor;

    LatticePoint apply(const std::int64_t (&v)[3]) const {
        LatticePoint out{};
        for (int r = 0; r < 3; ++r) out[r] = (m[r][0] * v[0] + m[r][1] * v[1] + m[r][2] * v[2]) / divisor;
        return out;
    }
};

IntegerRotation random_rotation(SplitMix64& rng) {
    constexpr std::int64_t kRadius = 1024;
    std::int64_t a, b, c, d, n;
    do {
        a = rng.between(-kRadius, kRadius), b = rng.between(-kRadius, kRadius);
        c = rng.between(-kRadius, kRadius), d = rng.between(-kRadius, kRadius);
        n = a * a + b * b + c * c + d * d;
    } while (n > kRadius * kRadius || n < kRadius * kRadius / 16);
    return {{{a * a + b * b - c * c - d * d, 2 * (b * c - a * d), 2 * (b * d + a * c)},
             {2 * (b * c + a * d), a * a - b * b + c * c - d * d, 2 * (c * d - a * b)},
             {2 * (b * d - a * c), 2 * (c * d + a * b), a * a - b * b - c * c + d * d}},
            n};
}

void add_triangle(Scene& scene, const std::array<LatticePoint, 3>& corners) {
    for (const LatticePoint& p : corners) {
        scene.indices.push_back(std::uint32_t(scene.vertices.size()));
        scene.vertices.emplace_back(float(p[0]) * kLatticeStep, float(p[1]) * kLatticeStep, float(p[2]) * kLatticeStep);
    }
}

/// One cluster triangle: rotated at random, centred where no vertex leaves the block.
void add_cluster_triangle(Scene& scene, std::uint32_t block, SplitMix64& rng) {
    const std::int64_t cell[3] = {block % 16, block / 16 % 16, block / 256};
    LatticePoint centre{};
    for (int axis = 0; axis < 3; ++axis) {
        const std::int64_t lo = cell[axis] * kBlockSide;
        centre[axis] = rng.between(lo + kCentreMargin, lo + kBlockSide - kCentreMargin);
    }
    const IntegerRotation rotation = random_rotation(rng);
    std::array<LatticePoint, 3> corners{};
    for (int k = 0; k < 3; ++k) {
        const LatticePoint offset = rotation.apply(kTemplate[k]);
        for (int axis = 0; axis < 3; ++axis) corners[k][axis] = centre[axis] + offset[axis];
    }
    add_triangle(scene, corners);
}

/// Two right triangles with a vertex on (0,0,0) and on (1,1,1): the bounds are the unit box.
void add_corner_triangles(Scene& scene) {
    constexpr std::int64_t s = kLatticeSide, l = kCornerLeg;
    add_triangle(scene, {{{0, 0, 0}, {l, 0, 0}, {0, l, 0}}});
    add_triangle(scene, {{{s, s, s}, {s - l, s, s}, {s, s - l, s}}});
}

}  // namespace

std::uint32_t sparse_block_count(double fill) {
    // fill * 4096 is exact (a power of two), so the rounding is the same everywhere.
    return std::max<std::uint32_t>(1, std::uint32_t(std::lround(fill * kSparseBlockCount)));
}

Scene make_sparse_scene(double fill, std::uint32_t seed) {
    if (!(fill > 0.0 && fill <= 1.0))
        throw std::invalid_argument("sparse fill " + std::to_string(fill) + " is outside (0, 1]");
    SplitMix64 rng(seed);
    const std::vector<std::uint32_t> blocks = choose_blocks(sparse_block_count(fill), rng);
    Scene scene;
    const std::uint32_t triangles = kSparseClusterTriangles + 2;
    scene.vertices.reserve(3 * triangles);
    scene.indices.reserve(3 * triangles);
    // As even as integer division allows: the first (65536 mod blocks) blocks get one more.
    const auto block_count = std::uint32_t(blocks.size());
    const std::uint32_t per_block = kSparseClusterTriangles / block_count;
    const std::uint32_t one_more = kSparseClusterTriangles % block_count;
    for (std::uint32_t i = 0; i < block_count; ++i)
        for (std::uint32_t t = 0; t < per_block + (i < one_more ? 1 : 0); ++t) add_cluster_triangle(scene, blocks[i], rng);
    add_corner_triangles(scene);

    const auto views = sparse_scene_views();
    const auto lights = sparse_scene_lights();
    scene.views.assign(views.begin(), views.end());
    scene.lights.assign(lights.begin(), lights.end());
    return scene;
}

// The eyes are 2.6 from the centre, beyond the 2.26 at which the box's bounding sphere
// (radius sqrt(3)/2) fills a 45-degree view; the directions are the sphereflake's views'.
std::array<Camera, 3> sparse_scene_views() {
    const Vec3 centre(0.5f, 0.5f, 0.5f), up(0, 0, 1);
    return {{{Vec3(2.32f, 1.63f, 1.97f), centre, up, 45.0f},
             {Vec3(-1.58f, -1.01f, 0.88f), centre, up, 45.0f},
             {Vec3(1.00f, -0.26f, 2.94f), centre, up, 45.0f}}};
}

std::array<Vec3, 3> sparse_scene_lights() { return {Vec3(2.0f, 1.2f, 2.6f), Vec3(-1.2f, 2.2f, 1.8f), Vec3(1.6f, -1.4f, 2.2f)}; }

}  // namespace lsb
