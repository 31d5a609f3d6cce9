#pragma once
/// `ntree[:N=n,d=d]` and `linespace[:N=n,d=d]`: the N-tree of the paper (section 3.1), with
/// or without the line-space skip condition (sections 3.2 to 3.4).
#include <memory>

#include "harness/core/accel.h"

namespace lsb {
std::unique_ptr<Accel> make_ntree_accel(int n, int max_depth, bool with_linespace);
}
