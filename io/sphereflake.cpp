#include "io/sphereflake.h"

#include <cmath>
#include <stdexcept>

namespace lsb {

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Dvec {
    double x = 0, y = 0, z = 0;
};

/// A 3x3 rotation applied to row vectors (v' = v M), the convention of SPD's libvec, so that
/// the arithmetic is the same as the reference implementation's.
struct RowMatrix {
    double m[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};

    Dvec apply(const Dvec& v) const {
        return {v.x * m[0][0] + v.y * m[1][0] + v.z * m[2][0], v.x * m[0][1] + v.y * m[1][1] + v.z * m[2][1],
                v.x * m[0][2] + v.y * m[1][2] + v.z * m[2][2]};
    }
};

/// As SPD's lib_normalize_vector: multiplies by the reciprocal length.
Dvec normalized(Dvec v) {
    const double len = std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
    if (len > 0) {
        const double inv = 1.0 / len;
        v = {v.x * inv, v.y * inv, v.z * inv};
    }
    return v;
}

/// SPD's lib_create_axis_rotate_matrix: right-handed rotation by `angle` about unit `a`.
RowMatrix axis_rotation(const Dvec& a, double angle) {
    const double c = std::cos(angle), s = std::sin(angle), t = 1.0 - c;
    RowMatrix r;
    r.m[0][0] = a.x * a.x + (1.0 - a.x * a.x) * c;
    r.m[0][1] = a.x * a.y * t + a.z * s;
    r.m[0][2] = a.x * a.z * t - a.y * s;
    r.m[1][0] = a.x * a.y * t - a.z * s;
    r.m[1][1] = a.y * a.y + (1.0 - a.y * a.y) * c;
    r.m[1][2] = a.y * a.z * t + a.x * s;
    r.m[2][0] = a.x * a.z * t + a.y * s;
    r.m[2][1] = a.y * a.z * t - a.x * s;
    r.m[2][2] = a.z * a.z + (1.0 - a.z * a.z) * c;
    return r;
}

/// SPD's lib_create_rotate_matrix for the Y and Z axes.
RowMatrix rotation_about_y(double angle) {
    RowMatrix r;
    const double c = std::cos(angle), s = std::sin(angle);
    r.m[0][0] = r.m[2][2] = c;
    r.m[2][0] = s;
    r.m[0][2] = -s;
    return r;
}
RowMatrix rotation_about_z(double angle) {
    RowMatrix r;
    const double c = std::cos(angle), s = std::sin(angle);
    r.m[0][0] = r.m[1][1] = c;
    r.m[0][1] = s;
    r.m[1][0] = -s;
    return r;
}

/// The 9 child directions in a frame whose up is +Z (balls.c, create_objset): a trio rotated
/// up by asin(2/sqrt(6)) about (1,-1,0), then copied at 0, 120 and 240 degrees about Z.
std::array<Dvec, 9> child_directions() {
    const double d = 1.0 / std::sqrt(2.0);
    Dvec trio[3] = {{d, d, 0.0}, {d, 0.0, -d}, {0.0, d, -d}};
    const RowMatrix tilt = axis_rotation(normalized({1.0, -1.0, 0.0}), std::asin(2.0 / std::sqrt(6.0)));
    for (Dvec& v : trio) v = tilt.apply(v);
    std::array<Dvec, 9> dirs;
    for (int set = 0; set < 3; ++set) {
        const RowMatrix spin = rotation_about_z(set * 2.0 * kPi / 3.0);
        for (int k = 0; k < 3; ++k) dirs[set * 3 + k] = spin.apply(trio[k]);
    }
    return dirs;
}

/// balls.c, output_object: the sphere, then its 9 children, depth first.
class SphereflakeBuilder {
public:
    explicit SphereflakeBuilder(std::vector<Sphere>& out) : out_(out), dirs_(child_directions()) {}

    /// `up` is the (near-unit) direction from the parent's centre; the child ratio is 1/3.
    void emit(int depth, const Dvec& center, double radius, const Dvec& up) {
        out_.push_back({Vec3(float(center.x), float(center.y), float(center.z)), float(radius)});
        if (depth == 0) return;
        const RowMatrix frame = frame_taking_z_to(up);
        const double scale = radius * (1.0 + kChildRatio);
        for (const Dvec& dir : dirs_) {
            const Dvec rotated = frame.apply(dir);
            const Dvec child{rotated.x * scale + center.x, rotated.y * scale + center.y, rotated.z * scale + center.z};
            const Dvec child_up{(child.x - center.x) / scale, (child.y - center.y) / scale, (child.z - center.z) / scale};
            emit(depth - 1, child, radius * kChildRatio, child_up);
        }
    }

private:
    static constexpr double kChildRatio = 1.0 / 3.0;

    /// Rotation about Z x up by acos(up.z); the 0.9999 epsilons are SPD's (the 2021 fix),
    /// since `up` may be slightly shorter than 1.
    static RowMatrix frame_taking_z_to(const Dvec& up) {
        if (up.z >= 0.9999) return RowMatrix{};
        if (up.z <= -0.9999) return rotation_about_y(kPi);
        const Dvec axis = normalized({-up.y, up.x, 0.0});  // (0,0,1) x up
        return axis_rotation(axis, std::acos(up.z));
    }

    std::vector<Sphere>& out_;
    std::array<Dvec, 9> dirs_;
};

}  // namespace

std::uint64_t sphereflake_sphere_count(int level) {
    std::uint64_t count = 0, power = 1;
    for (int n = 0; n <= level; ++n, power *= 9) count += power;
    return count;
}

Scene make_sphereflake(int level) {
    if (level < 0 || level > kMaxSphereflakeLevel)
        throw std::invalid_argument("sphereflake level " + std::to_string(level) + " is outside [0, " +
                                    std::to_string(kMaxSphereflakeLevel) + "]");
    Scene scene;
    scene.spheres.reserve(sphereflake_sphere_count(level));
    // The enclosing radius is 1; the root has radius 1/2 and looks up +Z.
    SphereflakeBuilder(scene.spheres).emit(level, {0.0, 0.0, 0.0}, 0.5, {0.0, 0.0, 1.0});

    // The SPD floor polygon (12, 12), (-12, 12), (-12, -12), (12, -12) at z = -1/2, as a fan.
    scene.vertices = {Vec3(12, 12, -0.5f), Vec3(-12, 12, -0.5f), Vec3(-12, -12, -0.5f), Vec3(12, -12, -0.5f)};
    scene.indices = {0, 1, 2, 0, 2, 3};
    return scene;
}

Camera spd_sphereflake_camera() { return {Vec3(2.1f, 1.3f, 1.7f), Vec3(0, 0, 0), Vec3(0, 0, 1), 45.0f}; }

std::array<Vec3, 3> spd_sphereflake_lights() { return {Vec3(4, 3, 2), Vec3(1, -4, 4), Vec3(-3, 1, 5)}; }

}  // namespace lsb
