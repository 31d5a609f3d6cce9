#pragma once
/// Pinhole camera of a scene view; primary rays go through pixel centres.
#include "core/ray.h"

namespace lsb {

struct Camera {
    Vec3 eye;
    Vec3 target;
    Vec3 up{0, 1, 0};
    float fov_y_deg = 45.0f;

    /// Ray through the centre of pixel (px, py) of a res x res image; py = 0 is the top row.
    Ray primary_ray(int px, int py, int res) const {
        const Vec3 w = normalize(target - eye);
        const Vec3 u = normalize(cross(w, up));
        const Vec3 v = cross(u, w);
        const float half = std::tan(fov_y_deg * 0.5f * 3.14159265358979f / 180.0f);
        const float sx = (2.0f * (float(px) + 0.5f) / float(res) - 1.0f) * half;
        const float sy = (1.0f - 2.0f * (float(py) + 0.5f) / float(res)) * half;
        Ray r;
        r.org = eye;
        r.dir = normalize(w + u * sx + v * sy);
        return r;
    }
};

}  // namespace lsb
