#pragma once
/// The floating-point state every traced chunk runs in, the same for every structure: SSE
/// flush-to-zero and denormals-are-zero, as Embree asks of every thread that traces
/// (rtcIntersect's documentation), set for the chunk and restored after it.
#include <xmmintrin.h>

#include <string>

namespace lsb {

/// MXCSR bits: FTZ (bit 15) and DAZ (bit 6).
inline constexpr unsigned kFlushDenormals = 0x8040u;

/// Sets FTZ and DAZ on this thread for its lifetime; puts the caller's MXCSR back after.
class DenormalsFlushed {
public:
    DenormalsFlushed() : saved_(_mm_getcsr()) { _mm_setcsr(saved_ | kFlushDenormals); }
    ~DenormalsFlushed() { _mm_setcsr(saved_); }
    DenormalsFlushed(const DenormalsFlushed&) = delete;
    DenormalsFlushed& operator=(const DenormalsFlushed&) = delete;

private:
    unsigned saved_;
};

/// Whether this thread flushes denormals now (both bits set).
inline bool denormals_flushed() { return (_mm_getcsr() & kFlushDenormals) == kFlushDenormals; }

/// The state as a row's accel_settings records it.
inline std::string fp_state_setting() { return "fp=ftz+daz"; }

}  // namespace lsb
