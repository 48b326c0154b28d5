#pragma once
// Threading policy shared by the OpenMP loops of the core.
#include <cstdint>

namespace flowarrest::sim {

// Loops over fewer items than this run on one thread: below it the fork/join barrier costs
// more than the work (measured in docs/performance.md). Results do not depend on it: every
// loop is deterministic for any thread count.
constexpr std::int64_t kMinParallelItems = 1024;

} // namespace flowarrest::sim
