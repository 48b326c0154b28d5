#pragma once
// The core's own team of threads: the per-step loops run on it instead of OpenMP regions.
//
// Why not OpenMP: libgomp enters the kernel (futex) at every fork, join and barrier, even with
// OMP_WAIT_POLICY=active, and on the paravirtualised machines this code is measured on a thread's
// vector loops run up to 1.8x slower for a while after each such call (docs/performance.md, "Two
// threads without system calls"). This team's workers wait by spinning on a shared counter, and
// sleep only after a few milliseconds without work, so a step's regions and barriers make no
// system call.
//
// The thread count stays the one the user sets (simulate --threads, OMP_NUM_THREADS,
// omp_set_num_threads): team_threads() reads it.
#include <cstdint>
#include <type_traits>
#include <utility>

namespace flowarrest::sim {

// The thread count the core's loops use: omp_get_max_threads(), at least 1.
int team_threads();

namespace detail {
using TeamBody = void (*)(void* context, int thread, int threads);
void run_team_body(int threads, TeamBody body, void* context);
} // namespace detail

// Calls body(t, threads) once for every t in [0, threads), all at once, the caller being
// thread 0, and returns when every call has returned (an exception thrown by a call is
// rethrown here). threads is the count asked for, or 1 when the team is busy: a call made from
// inside a body, or from another thread while a run uses the team. So a body must give the same
// result for any thread count, which every loop of the core does. A body that can throw must not
// wait at team_barrier (the other threads would wait there for it forever).
template <class Body>
void run_team(int threads, Body&& body) {
    auto call = [](void* context, int thread, int count) {
        (*static_cast<std::remove_reference_t<Body>*>(context))(thread, count);
    };
    detail::run_team_body(threads, call, const_cast<void*>(static_cast<const void*>(&body)));
}

// Waits until every thread of the current run_team call has reached it. Only inside a body;
// a no-op when the body runs alone.
void team_barrier();

// Thread t's share of [0, n) out of threads: contiguous, sizes differing by at most one.
inline std::pair<std::int64_t, std::int64_t> team_block(std::int64_t n, int t, int threads) {
    return {n * t / threads, n * (t + 1) / threads};
}

} // namespace flowarrest::sim
