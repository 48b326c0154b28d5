// The core's thread team (sim/thread_team.hpp): every thread index runs once per call, all at
// once (a barrier inside a body would otherwise never open), the caller sees every write, a
// busy team runs the body alone, and a worker's exception reaches the caller.
#include "sim/parallel.hpp"
#include "sim/thread_team.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <atomic>
#include <numeric>
#include <stdexcept>
#include <thread>
#include <vector>

using namespace flowarrest::sim;

namespace {

// Sets the thread count for one test and restores it.
struct ThreadCount {
    int saved = omp_get_max_threads();
    explicit ThreadCount(int threads) { omp_set_num_threads(threads); }
    ~ThreadCount() { omp_set_num_threads(saved); }
};

} // namespace

TEST(ThreadTeam, EveryThreadRunsOnceAndTheBarrierHoldsThemTogether) {
    for (int threads : {1, 2, 3, 4}) {
        std::vector<int> calls(static_cast<std::size_t>(threads), 0);
        std::atomic<int> arrived{0};
        std::vector<int> seen_after_barrier(static_cast<std::size_t>(threads), -1);
        for (int round = 0; round < 200; ++round) {
            arrived = 0;
            run_team(threads, [&](int t, int count) {
                ASSERT_EQ(count, threads);
                ++calls[static_cast<std::size_t>(t)];
                arrived.fetch_add(1);
                team_barrier();
                // After the barrier every thread has arrived: a barrier that let one through
                // early, or a team that ran the bodies one after another, fails here.
                seen_after_barrier[static_cast<std::size_t>(t)] = arrived.load();
                team_barrier();
            });
            for (int t = 0; t < threads; ++t)
                ASSERT_EQ(seen_after_barrier[static_cast<std::size_t>(t)], threads)
                    << "threads " << threads << ", round " << round << ", thread " << t;
        }
        for (int t = 0; t < threads; ++t)
            EXPECT_EQ(calls[static_cast<std::size_t>(t)], 200) << "thread " << t;
    }
}

TEST(ThreadTeam, TheCallerSeesEveryWriteOfEveryThread) {
    const std::int64_t n = 100000;
    std::vector<double> values(static_cast<std::size_t>(n), 0.0);
    for (int round = 1; round <= 50; ++round) {
        run_team(2, [&](int t, int count) {
            const auto [begin, end] = team_block(n, t, count);
            for (auto i = begin; i < end; ++i)
                values[static_cast<std::size_t>(i)] = round;
        });
        for (std::int64_t i = 0; i < n; i += 997)
            ASSERT_EQ(values[static_cast<std::size_t>(i)], round) << "item " << i;
        ASSERT_EQ(values.back(), round);
    }
}

TEST(ThreadTeam, ABusyTeamRunsTheBodyAlone) {
    // Nested: the inner call runs as one thread, and its barrier does not wait for anyone.
    std::vector<int> inner_counts(2, 0);
    run_team(2, [&](int t, int) {
        run_team(2, [&](int inner_t, int inner_count) {
            EXPECT_EQ(inner_t, 0);
            inner_counts[static_cast<std::size_t>(t)] = inner_count;
            team_barrier();
        });
    });
    EXPECT_EQ(inner_counts, (std::vector<int>{1, 1}));
    // Two callers at once: one gets the team, the other runs alone; both finish with the sum.
    const std::int64_t n = 20000;
    auto sum_with_team = [&] {
        long total = 0;
        for (int round = 0; round < 300; ++round) {
            std::vector<long> partial(4, 0);
            run_team(2, [&](int t, int count) {
                const auto [begin, end] = team_block(n, t, count);
                for (auto i = begin; i < end; ++i)
                    partial[static_cast<std::size_t>(t)] += i;
                team_barrier();
            });
            total += std::accumulate(partial.begin(), partial.end(), 0L);
        }
        return total;
    };
    long a = 0, b = 0;
    std::thread other([&] { a = sum_with_team(); });
    b = sum_with_team();
    other.join();
    const long expected = 300L * n * (n - 1) / 2;
    EXPECT_EQ(a, expected);
    EXPECT_EQ(b, expected);
}

TEST(ThreadTeam, AWorkersExceptionReachesTheCaller) {
    EXPECT_THROW(run_team(2,
                          [](int t, int) {
                              if (t == 1)
                                  throw std::runtime_error("worker");
                          }),
                 std::runtime_error);
    EXPECT_THROW(run_team(2,
                          [](int t, int) {
                              if (t == 0)
                                  throw std::runtime_error("caller");
                          }),
                 std::runtime_error);
    // The team still works afterwards.
    std::atomic<int> calls{0};
    run_team(2, [&](int, int) { calls.fetch_add(1); });
    EXPECT_EQ(calls.load(), 2);
}

TEST(ThreadTeam, BlocksCoverTheRangeOnceForAnyCount) {
    for (std::int64_t n : {0, 1, 7, 1024, 100003})
        for (int threads : {1, 2, 3, 5}) {
            std::int64_t next = 0;
            for (int t = 0; t < threads; ++t) {
                const auto [begin, end] = team_block(n, t, threads);
                ASSERT_EQ(begin, next);
                ASSERT_LE(end - begin, n / threads + 1);
                next = end;
            }
            ASSERT_EQ(next, n);
        }
    // for_blocks on the team: every item once, with the thread count the user set.
    const ThreadCount two(2);
    const std::int64_t n = 50000;
    std::vector<int> hits(static_cast<std::size_t>(n), 0);
    for_blocks(n, [&](std::int64_t begin, std::int64_t end) {
        for (auto i = begin; i < end; ++i)
            ++hits[static_cast<std::size_t>(i)];
    });
    for (std::int64_t i = 0; i < n; ++i)
        ASSERT_EQ(hits[static_cast<std::size_t>(i)], 1) << "item " << i;
    EXPECT_EQ(team_threads(), 2);
}
