#pragma once
/// A simulated cache for the counting pass (HARNESS.md, "Counters"): which of the structure's
/// lines a ray reads would have missed in a 32 KiB, a 512 KiB and a 16 MiB cache (16-way, LRU,
/// 64-byte lines) that saw every earlier ray of the same counting pass on this thread. Fixed
/// sizes, not the machine's, so that the counts stay machine-independent; `lsbench calibrate`
/// prices a miss on the machine. A line right after another line the ray reads is taken as
/// prefetched: it enters the caches but its miss is not counted (a block's 5 lines cost one).
#include <cstdint>
#include <vector>

namespace lsb {

class SetAssociativeLru {
public:
    explicit SetAssociativeLru(std::uint32_t bytes) : sets_(bytes / 64 / kWays), tags_(sets_ * kWays, ~0ull), age_(sets_ * kWays, 0) {}

    /// Reads `line`; true when it was not held (a miss, after which it is).
    bool miss(std::uint64_t line) {
        const std::uint64_t set = mix(line) % sets_;
        std::uint64_t* tags = &tags_[set * kWays];
        std::uint32_t* age = &age_[set * kWays];
        ++clock_;
        std::uint32_t oldest = 0;
        for (std::uint32_t w = 0; w < kWays; ++w) {
            if (tags[w] == line) {
                age[w] = clock_;
                return false;
            }
            if (age[w] < age[oldest]) oldest = w;
        }
        tags[oldest] = line;
        age[oldest] = clock_;
        return true;
    }

private:
    static constexpr std::uint32_t kWays = 16;
    static std::uint64_t mix(std::uint64_t x) {  // spreads strided lines over the sets
        x ^= x >> 31;
        x *= 0x9e3779b97f4a7c15ull;
        return x ^ (x >> 29);
    }
    std::uint64_t sets_;
    std::vector<std::uint64_t> tags_;
    std::vector<std::uint32_t> age_;
    std::uint32_t clock_ = 0;
};

/// The two simulated levels of one thread, fresh for every counting pass (counting_pass()).
struct SimulatedCaches {
    static constexpr std::uint32_t kTinyBytes = 32u << 10, kSmallBytes = 512u << 10, kLargeBytes = 16u << 20;
    SetAssociativeLru tiny{kTinyBytes}, small{kSmallBytes}, large{kLargeBytes};
    std::uint64_t pass = 0;

    /// This thread's caches for counting pass `pass`, emptied when a new pass begins.
    static SimulatedCaches& of_pass(std::uint64_t pass) {
        thread_local SimulatedCaches caches;
        if (caches.pass != pass) {
            caches = SimulatedCaches{};
            caches.pass = pass;
        }
        return caches;
    }
};

/// The number of the current counting pass: begin_counting_pass() starts a new one, so that
/// no pass sees the lines of an earlier structure or batch.
std::uint64_t counting_pass();
void begin_counting_pass();

}  // namespace lsb
