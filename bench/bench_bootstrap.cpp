// bench_bootstrap: BCa bootstrap of the mean and of Delta = std/mean (postprocess bootstrap)
// on n log-normal arrest times, B resamples. Prints one TSV row per repeat:
// n, resamples, threads, seconds, ns_per_draw.
//   bench_bootstrap [--n N] [--resamples B] [--threads T] [--repeat R] [--data FILE]
#include "analysis/bootstrap.hpp"

#include <omp.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <string>
#include <vector>

int main(int argc, char** argv) {
    long n = 1000, resamples = 100000;
    int threads = 1, repeat = 5;
    std::string data;
    for (int k = 1; k + 1 < argc; k += 2) {
        const std::string a = argv[k];
        if (a == "--n")
            n = std::atol(argv[k + 1]);
        else if (a == "--resamples")
            resamples = std::atol(argv[k + 1]);
        else if (a == "--threads")
            threads = std::atoi(argv[k + 1]);
        else if (a == "--repeat")
            repeat = std::atoi(argv[k + 1]);
        else if (a == "--data")
            data = argv[k + 1];
        else {
            std::fprintf(stderr, "bench_bootstrap: error: unknown option %s\n", a.c_str());
            return 2;
        }
    }
    std::vector<double> t;
    if (!data.empty()) {
        std::ifstream in(data);
        double v;
        while (in >> v)
            t.push_back(v);
        n = static_cast<long>(t.size());
    } else {
        std::mt19937_64 rng(1);
        std::lognormal_distribution<double> dist(5.0, 1.0);
        for (long i = 0; i < n; ++i)
            t.push_back(dist(rng));
    }
    omp_set_num_threads(threads);
    flowarrest::analysis::BootstrapOptions options;
    options.resamples = resamples;
    std::puts("n\tresamples\tthreads\tseconds\tns_per_draw\tbca_low_mean\tbca_high_mean");
    for (int r = 0; r < repeat; ++r) {
        const double t0 = omp_get_wtime();
        const auto result = flowarrest::analysis::bootstrap_mean_and_delta(t, options);
        const double s = omp_get_wtime() - t0;
        std::printf("%ld\t%ld\t%d\t%.4f\t%.3f\t%.6g\t%.6g\n", n, resamples, threads, s,
                    1e9 * s / (static_cast<double>(n) * static_cast<double>(resamples)),
                    result.mean.bca_low, result.mean.bca_high);
    }
    return 0;
}
