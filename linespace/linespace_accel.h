#pragma once
/// `ntree[:N=n,d=d,leaf=L,dense=0|1,expand=0|1,auto=0|1,packet=0|8|64]` and
/// `linespace[:N=n,d=d,leaf=L,dense=0|1,share=P,mode=paper|table,M=m,...,expand=0|1,auto=0|1,packet=0|8|64]`: the
/// N-tree of the paper (section 3.1), with or without a line-space skip (sections 3.2 to 3.4),
/// with or without cell expansion (cell_expansion.h), at the given N and leaf threshold or
/// with N and the leaves chosen by the cost model (auto=1, ntree_auto.h).
///   mode=paper: the paper's per-node line spaces (Algorithm 2), looked up at node entry;
///     `share` > 0 keeps them only for the nodes where they pay most (linespace_builder.h).
///   mode=table: one shaft table shared by every node, at M patches per face side
///     (shaft_table.h), looked up at node entry and again after the ray leaves a non-empty
///     cell, for the rest of its walk through the node.
#include <memory>
#include <string>

#include "core/accel.h"
#include "linespace/ntree_packet.h"
#include "linespace/ntree_builder.h"

namespace lsb {

inline constexpr int kMaxLineSpaceShare = 1000;
/// Largest `leaf` the registry accepts.
inline constexpr int kMaxNTreeLeaf = 4096;

enum class LineSpaceMode { kPaper = 0, kTable = 1 };
/// The registry's names of the modes, in enum order.
inline const char* const kLineSpaceModeNames[] = {"paper", "table"};

struct NTreeAccelConfig {
    int n = 8;
    int max_depth = 3;
    std::uint32_t max_leaf_prims = kDefaultMaxLeafPrims;
    bool dense = false;        ///< all N^3 child records per inner node (the paper's layout)
    bool with_linespace = false;
    LineSpaceMode mode = LineSpaceMode::kPaper;
    int share_percent = 0;     ///< mode=paper only
    int table_resolution = 0;  ///< mode=table only: M, 0 = chosen from the tree's size
    int approx_depth = 0;      ///< mode=paper only: approximate any-hit from this depth (0: exact)
    bool counting = false;     ///< mode=paper, share 0: counters per shaft, a dense tree, updates in place
    bool expand = false;       ///< cell expansion (cell_expansion.h), with or without a line space
    int packet = 0;  ///< 8: packets of 8 consecutive rays walk together (ntree_packet.h); 64: tiles of 8 packets; 0: alone
    PacketLookup packet_lookup = PacketLookup::kRay;  ///< with packet and a line space: per ray, or per packet
    bool auto_params = false;  ///< auto=1: N (up to n) and where to stop (down to max_depth) by the cost model (ntree_auto.h)
    /// The structure's spec(): the registry hands down AccelSpec::canonical() (harness/registry.cpp),
    /// the one home of the keys' names and order. Empty (made without the registry, as tests do):
    /// "ntree" or "linespace" alone.
    std::string spec;
};

/// Ranges as the registry checks them (std::invalid_argument otherwise); a key that does not
/// go with the others (share without the paper's mode, M without the table) is an InputError.
std::unique_ptr<Accel> make_ntree_accel(const NTreeAccelConfig& config);

/// The plain N-tree or the paper's line space with the given threshold and share (tests), named
/// as the registry names it ("linespace:N=9,d=3,share=10").
std::unique_ptr<Accel> make_ntree_accel(int n, int max_depth, bool with_linespace,
                                        std::uint32_t max_leaf_prims = kDefaultMaxLeafPrims, int share_percent = 0);
}  // namespace lsb
