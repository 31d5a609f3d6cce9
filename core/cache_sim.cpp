#include "core/cache_sim.h"

#include <atomic>

namespace lsb {
namespace {
std::atomic<std::uint64_t> g_pass{1};
}  // namespace

std::uint64_t counting_pass() { return g_pass.load(std::memory_order_relaxed); }
void begin_counting_pass() { g_pass.fetch_add(1, std::memory_order_relaxed); }

}  // namespace lsb
