#pragma once
/// splitmix64 (Steele, Lea and Flood 2014): the generated scenes' and workloads' one source of
/// randomness, the same numbers on every platform (std:: distributions are not).
#include <cstdint>

namespace lsb {

class SplitMix64 {
public:
    explicit SplitMix64(std::uint64_t seed) : state_(seed) {}

    std::uint64_t next() {
        std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        return z ^ (z >> 31);
    }

    /// An integer in [0, n), n <= 2^32, by multiply-and-shift of the top 32 bits (bias < n / 2^32).
    std::int64_t below(std::uint64_t n) { return std::int64_t(((next() >> 32) * n) >> 32); }

    /// An integer in [lo, hi].
    std::int64_t between(std::int64_t lo, std::int64_t hi) { return lo + below(std::uint64_t(hi - lo + 1)); }

private:
    std::uint64_t state_;
};

}  // namespace lsb
