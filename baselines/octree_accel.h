#pragma once
/// `octree[:depth=D,leaf=L]`: octree of maximum depth D, leaves split above L primitives,
/// parametric top-down traversal (Revelles, Urena, Lastra 2000).
#include <memory>

#include "baselines/octree.h"
#include "core/accel.h"

namespace lsb {
/// depth in 1..kMaxOctreeDepth, leaf_size in 1..kMaxOctreeLeaf (the registry checks).
std::unique_ptr<Accel> make_octree_accel(int depth, int leaf_size);
}
