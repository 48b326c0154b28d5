#pragma once
// Nonparametric bootstrap of the mean arrest time and of Delta = std / mean (the paper's
// Fig. 4b; std is the population standard deviation, Delta = sqrt(<t^2> - <t>^2) / <t>), with
// percentile and BCa intervals (Efron 1987). Pass the arrested runs' times.
//
// Resample b draws its n indices from its own generator, seeded from (seed, b), so the result
// depends on the seed only, not on the number of threads.
#include "analysis/fit_status.hpp"

#include <cstdint>
#include <span>
#include <string>

namespace flowarrest::analysis {

struct BootstrapOptions {
    long resamples = 100000; // B; the paper used 1e5
    std::uint64_t seed = 1;
    double confidence = 0.95; // two-sided
};

struct BootstrapInterval {
    double estimate = 0;       // the statistic of the sample itself
    double standard_error = 0; // std (ddof 1) of the B resampled statistics
    double percentile_low = 0, percentile_high = 0;
    double bca_low = 0, bca_high = 0;
    double bias_correction = 0; // z0
    double acceleration = 0;    // a, from the jackknife
};

struct BootstrapResult {
    BootstrapInterval mean;
    BootstrapInterval delta;
    long n = 0;
    long resamples = 0;
    FitStatus status = FitStatus::invalid_input;
    std::string message;
    bool ok() const { return status == FitStatus::ok; }
};

BootstrapResult bootstrap_mean_and_delta(std::span<const double> t,
                                         const BootstrapOptions& options = {});

// Quantile of sorted values with linear interpolation at position q (n - 1) (numpy's default).
double sorted_quantile(std::span<const double> sorted, double q);

} // namespace flowarrest::analysis
