#pragma once
// Threading policy shared by the loops of the core, which run on the thread team
// (sim/thread_team.hpp).
#include "sim/thread_team.hpp"

#include <cstdint>

namespace flowarrest::sim {

// Loops over fewer items than this run on one thread: below it the fork/join barrier costs
// more than the work (measured in docs/performance.md). Results do not depend on it: every
// loop is deterministic for any thread count.
constexpr std::int64_t kMinParallelItems = 1024;

// f(begin, end) over [0, n): one call below kMinParallelItems or with one thread, else one
// contiguous block per thread of the team. For loops whose items are independent.
template <class RangeFunction>
void for_blocks(std::int64_t n, RangeFunction&& f) {
    const int threads = n >= kMinParallelItems ? team_threads() : 1;
    if (threads == 1) {
        f(std::int64_t{0}, n);
        return;
    }
    run_team(threads, [&](int t, int count) {
        const auto [begin, end] = team_block(n, t, count);
        f(begin, end);
    });
}

} // namespace flowarrest::sim
