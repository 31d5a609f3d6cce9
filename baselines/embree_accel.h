#pragma once
/// `embree`: Intel Embree 3's BVH behind the same interface, queried one ray at a time, in
/// packets or as streams (EmbreeMode).
#include <memory>
#include <string>

#include "core/accel.h"

namespace lsb {

/// How the structure queries Embree: rtcIntersect1 per ray (single, the default and the
/// reference of every comparison), rtcIntersect4/8/16 on packets of consecutive rays, or
/// rtcIntersect1M on streams of a whole chunk with the chunk's coherence as context flag.
/// Packets are accepted only at the widths native to the pinned ISA (Embree emulates any
/// other width through its stream code; DESIGN.md, "Embree's query modes").
enum class EmbreeMode { single, packet4, packet8, packet16, stream };
inline constexpr const char* kEmbreeModeNames[] = {"single", "packet4", "packet8", "packet16", "stream"};

/// The ISA Embree is pinned to on this machine: "avx2" when the CPU has it, else "sse4.2".
std::string embree_isa();

/// refit: its geometry is built for refitting (RTC_BUILD_QUALITY_REFIT) and insert() refits it
/// to the scene's moved primitives (`lsbench update`). coherent: single rays and packets get the
/// chunk's coherence as their context flag, as streams always do (Embree 4's advice for
/// primary rays: packets with the coherent flag).
std::unique_ptr<Accel> make_embree_accel(EmbreeMode mode = EmbreeMode::single, bool refit = false,
                                         bool coherent = false);

}  // namespace lsb
