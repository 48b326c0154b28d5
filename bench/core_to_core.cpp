// What it costs one core to use data the other core just wrote (docs/performance.md, "Two
// threads without system calls"). Two measurements between the threads pinned to cpus 0 and 1:
//   round_trip_ns  a flag passed back and forth through one cache line (two one-way transfers);
//   read_GBps      thread on cpu 0 sums a buffer right after the thread on cpu 1 wrote it
//                  ("after_other_wrote"), then again ("local"), for buffers of 256 KiB - 16 MiB.
// On a machine whose two cores share a cache the two read columns are close; where they sit on
// different dies, a line the other core wrote costs several times more to read.
// Usage: core_to_core [ROUND_TRIPS]
#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>
#include <vector>

namespace {

void pin_to(int cpu) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(static_cast<std::size_t>(cpu), &set);
    pthread_setaffinity_np(pthread_self(), sizeof set, &set);
}

double seconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Eight independent sums, so that the read is limited by the memory system, not by the latency
// of one chain of additions.
double sum(const std::vector<double>& v) {
    double a[8] = {};
    for (std::size_t i = 0; i + 8 <= v.size(); i += 8)
        for (int k = 0; k < 8; ++k)
            a[k] += v[i + static_cast<std::size_t>(k)];
    double s = 0;
    for (double x : a)
        s += x;
    return s;
}

} // namespace

int main(int argc, char** argv) {
    const long round_trips = argc > 1 ? std::atol(argv[1]) : 200000;
    if (round_trips < 1) {
        std::fprintf(stderr, "core_to_core: usage: core_to_core [ROUND_TRIPS >= 1]\n");
        return 2;
    }
    alignas(64) static std::atomic<long> flag{0};
    std::thread partner([&] {
        pin_to(1);
        for (long i = 0; i < round_trips; ++i) {
            while (flag.load(std::memory_order_acquire) != 2 * i + 1) {
            }
            flag.store(2 * i + 2, std::memory_order_release);
        }
    });
    pin_to(0);
    const auto start = std::chrono::steady_clock::now();
    for (long i = 0; i < round_trips; ++i) {
        flag.store(2 * i + 1, std::memory_order_release);
        while (flag.load(std::memory_order_acquire) != 2 * i + 2) {
        }
    }
    const double round_trip_ns = seconds_since(start) / static_cast<double>(round_trips) * 1e9;
    partner.join();
    std::printf("measurement\tbytes\tvalue\n");
    std::printf("round_trip_ns\t64\t%.1f\n", round_trip_ns);

    double checksum = 0;
    for (std::size_t bytes : {std::size_t{256} << 10, std::size_t{1} << 20, std::size_t{4} << 20,
                              std::size_t{16} << 20}) {
        std::vector<double> buffer(bytes / sizeof(double), 1.0);
        const int reps = std::max(20, static_cast<int>(2e9 / static_cast<double>(bytes)));
        std::atomic<int> phase{0};
        std::thread writer([&] {
            pin_to(1);
            for (int r = 0; r < reps; ++r) {
                while (phase.load() != 2 * r + 1) {
                }
                for (std::size_t i = 0; i < buffer.size(); ++i)
                    buffer[i] = static_cast<double>(r) + static_cast<double>(i);
                phase.store(2 * r + 2);
            }
        });
        double after_write = 0, local = 0;
        for (int r = 0; r < reps; ++r) {
            phase.store(2 * r + 1);
            while (phase.load() != 2 * r + 2) {
            }
            auto t0 = std::chrono::steady_clock::now();
            checksum += sum(buffer);
            after_write += seconds_since(t0);
            t0 = std::chrono::steady_clock::now();
            checksum += sum(buffer);
            local += seconds_since(t0);
        }
        writer.join();
        const double total = static_cast<double>(bytes) * reps;
        std::printf("read_GBps_after_other_wrote\t%zu\t%.2f\n", bytes, total / after_write / 1e9);
        std::printf("read_GBps_local\t%zu\t%.2f\n", bytes, total / local / 1e9);
    }
    return checksum == 0.5 ? 1 : 0; // keeps the sums
}
