#pragma once
/// `embree`: Intel Embree 3's BVH behind the same interface, single-ray queries.
#include <memory>

#include "core/accel.h"

namespace lsb {
std::unique_ptr<Accel> make_embree_accel();
}
