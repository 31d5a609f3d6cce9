#pragma once
/// `ntree[:N=n,d=d]` and `linespace[:N=n,d=d]`: the N-tree of the paper (section 3.1), with
/// or without the line-space skip condition (sections 3.2 to 3.4).
#include <memory>

#include "harness/core/accel.h"
#include "linespace/ntree_builder.h"

namespace lsb {
/// N in 2..16, d in 1..8 (InputError otherwise). `max_leaf_prims` is the subdivision
/// threshold (tests lower it to build deep trees on small scenes).
std::unique_ptr<Accel> make_ntree_accel(int n, int max_depth, bool with_linespace,
                                        std::uint32_t max_leaf_prims = kDefaultMaxLeafPrims);
}
