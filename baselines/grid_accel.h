#pragma once
/// `grid[:res=R]`: uniform grid, R x R x R cells over the scene bounds, 3D-DDA traversal.
#include <memory>

#include "baselines/grid.h"
#include "core/accel.h"

namespace lsb {
/// res in 0..kMaxGridRes (the registry checks); res = 0 picks a resolution from the primitive count (rule in the README).
std::unique_ptr<Accel> make_grid_accel(int res);
}
