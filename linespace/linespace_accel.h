#pragma once
/// `ntree[:N=n,d=d]` and `linespace[:N=n,d=d,share=p]`: the N-tree of the paper (section
/// 3.1), with or without the line-space skip condition (sections 3.2 to 3.4); `share` > 0
/// keeps line spaces only for the nodes where they pay most, within p % of the tree's bytes
/// (linespace_builder.h).
#include <memory>

#include "core/accel.h"
#include "linespace/ntree_builder.h"

namespace lsb {

inline constexpr int kMaxLineSpaceShare = 1000;

/// N in kNTreeMinN..kNTreeMaxN, d in kNTreeMinDepth..kNTreeMaxDepth, share in
/// 0..kMaxLineSpaceShare and 0 without the line space (the registry checks). `max_leaf_prims` is the subdivision threshold (tests lower it to build deep
/// trees on small scenes).
std::unique_ptr<Accel> make_ntree_accel(int n, int max_depth, bool with_linespace,
                                        std::uint32_t max_leaf_prims = kDefaultMaxLeafPrims, int share_percent = 0);
}
