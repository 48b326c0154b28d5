#include "sim/thread_team.hpp"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cctype>
#include <condition_variable>
#include <cstdlib>
#include <exception>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace flowarrest::sim {

namespace {

void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#elif defined(__aarch64__)
    asm volatile("yield");
#endif
}

// A worker spins this long without work before it sleeps: longer than the serial parts of a
// step (a list rebuild at N = 1e5 is about 10 ms on one core, so a rebuild may cost one wake-up),
// short enough that an idle process gives its cores back at once to a human's eye. With
// OMP_WAIT_POLICY=passive (what ctest sets, running tests side by side on 2 cores) workers
// sleep at once, as libgomp's do.
std::chrono::nanoseconds spin_before_sleep() {
    static const std::chrono::nanoseconds budget = [] {
        const char* policy = std::getenv("OMP_WAIT_POLICY");
        std::string value = policy ? policy : "";
        std::transform(value.begin(), value.end(), value.begin(),
                       [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
        return value == "passive" ? std::chrono::nanoseconds(0)
                                  : std::chrono::nanoseconds(std::chrono::milliseconds(2));
    }();
    return budget;
}

// Waits until done() holds: spins, and yields its time slice after a while so that a
// machine with more runnable threads than cores (tests side by side) still makes progress.
template <class Done>
void spin_until(Done done) {
    for (unsigned spins = 0; !done(); ++spins) {
        if (spins < 4096)
            cpu_relax();
        else
            std::this_thread::yield();
    }
}

// The thread count of the body this thread is running, 0 outside every body.
thread_local int tl_body_threads = 0;

class Team {
public:
    Team() = default;
    Team(const Team&) = delete;
    Team& operator=(const Team&) = delete;

    ~Team() {
        {
            std::lock_guard lock(sleep_mutex_);
            stopping_.store(true, std::memory_order_relaxed);
            generation_.fetch_add(1, std::memory_order_seq_cst);
        }
        wake_.notify_all();
        for (auto& worker : workers_)
            worker.join();
    }

    // The caller holds busy.
    void run(int threads, detail::TeamBody body, void* context) {
        add_workers(threads - 1);
        body_ = body;
        context_ = context;
        threads_.store(threads, std::memory_order_relaxed);
        finished_.store(0, std::memory_order_relaxed);
        // seq_cst on both sides with sleepers_: either this thread sees a sleeper and wakes it,
        // or the sleeper sees the new generation before it waits.
        generation_.fetch_add(1, std::memory_order_seq_cst);
        if (sleepers_.load(std::memory_order_seq_cst) > 0) {
            std::lock_guard lock(sleep_mutex_);
            wake_.notify_all();
        }
        std::exception_ptr error;
        call(0, error);
        spin_until([&] { return finished_.load(std::memory_order_acquire) == threads - 1; });
        for (auto& e : errors_) { // the caller's error first, then the lowest thread's
            if (!error)
                error = e;
            e = nullptr;
        }
        if (error)
            std::rethrow_exception(error);
    }

    // A centralised barrier: the last to arrive resets the count, then opens the next generation.
    void barrier(int threads) {
        const auto generation = barrier_generation_.load(std::memory_order_acquire);
        if (barrier_arrived_.fetch_add(1, std::memory_order_acq_rel) == threads - 1) {
            barrier_arrived_.store(0, std::memory_order_relaxed);
            barrier_generation_.store(generation + 1, std::memory_order_release);
            return;
        }
        spin_until([&] {
            return barrier_generation_.load(std::memory_order_acquire) != generation;
        });
    }

    std::mutex busy;

private:
    void add_workers(int count) {
        if (errors_.size() < static_cast<std::size_t>(count) + 1)
            errors_.resize(static_cast<std::size_t>(count) + 1);
        while (workers_.size() < static_cast<std::size_t>(count)) {
            const int index = static_cast<int>(workers_.size()) + 1;
            const auto seen = generation_.load(std::memory_order_relaxed);
            workers_.emplace_back([this, index, seen] { work(index, seen); });
        }
    }

    void call(int thread, std::exception_ptr& error) {
        const int threads = threads_.load(std::memory_order_relaxed);
        tl_body_threads = threads;
        try {
            body_(context_, thread, threads);
        } catch (...) {
            error = std::current_exception();
        }
        tl_body_threads = 0;
    }

    void work(int index, std::uint64_t seen) {
        for (;;) {
            seen = next_generation(seen);
            if (stopping_.load(std::memory_order_relaxed))
                return;
            if (index < threads_.load(std::memory_order_relaxed)) {
                call(index, errors_[static_cast<std::size_t>(index)]);
                finished_.fetch_add(1, std::memory_order_release);
            }
        }
    }

    std::uint64_t next_generation(std::uint64_t seen) {
        const auto budget = spin_before_sleep();
        const auto start = std::chrono::steady_clock::now();
        for (unsigned spins = 1; budget.count() > 0; ++spins) {
            const auto generation = generation_.load(std::memory_order_acquire);
            if (generation != seen)
                return generation;
            cpu_relax();
            if (spins % 1024 == 0 && std::chrono::steady_clock::now() - start > budget)
                break;
        }
        std::unique_lock lock(sleep_mutex_);
        sleepers_.fetch_add(1, std::memory_order_seq_cst);
        wake_.wait(lock, [&] { return generation_.load(std::memory_order_seq_cst) != seen; });
        sleepers_.fetch_sub(1, std::memory_order_relaxed);
        return generation_.load(std::memory_order_acquire);
    }

    std::vector<std::thread> workers_;
    std::vector<std::exception_ptr> errors_; // one per thread; thread t writes only its own
    // The current call: written before generation_ advances, read after it is seen. The
    // thread count and the stop flag are atomic because a worker that takes no part in a call
    // may still be reading them when the next call is set up (the caller waits only for the
    // workers that take part); their order comes from generation_.
    detail::TeamBody body_ = nullptr;
    void* context_ = nullptr;
    std::atomic<int> threads_{1};
    std::atomic<bool> stopping_{false};

    alignas(64) std::atomic<std::uint64_t> generation_{0};
    alignas(64) std::atomic<int> finished_{0};
    alignas(64) std::atomic<int> barrier_arrived_{0};
    alignas(64) std::atomic<std::uint64_t> barrier_generation_{0};
    alignas(64) std::atomic<int> sleepers_{0};
    std::mutex sleep_mutex_;
    std::condition_variable wake_;
};

Team& the_team() {
    static Team team;
    return team;
}

} // namespace

int team_threads() { return std::max(1, omp_get_max_threads()); }

namespace detail {

void run_team_body(int threads, TeamBody body, void* context) {
    const auto alone = [&] {
        const int outer = std::exchange(tl_body_threads, 1);
        try {
            body(context, 0, 1);
        } catch (...) {
            tl_body_threads = outer;
            throw;
        }
        tl_body_threads = outer;
    };
    if (threads <= 1 || tl_body_threads != 0) {
        alone();
        return;
    }
    Team& team = the_team();
    std::unique_lock lock(team.busy, std::try_to_lock);
    if (!lock.owns_lock()) {
        alone();
        return;
    }
    team.run(threads, body, context);
}

} // namespace detail

void team_barrier() {
    if (tl_body_threads > 1)
        the_team().barrier(tl_body_threads);
}

} // namespace flowarrest::sim
