#pragma once
// Two-sample Kolmogorov-Smirnov test: how far apart two empirical distributions are (the
// speed-accuracy study compares the t_c of a cheap setting with the reference setting's on
// the same seeds). Uncensored samples only: a censored run has no t_c to place.
#include "analysis/fit_status.hpp"

#include <span>
#include <string>

namespace flowarrest::analysis {

struct KsResult {
    double statistic = 0; // D = sup |F_a - F_b|
    double p_value = 1;   // two-sided, exact: P(D_nm >= D) under one common continuous law
    long n_a = 0, n_b = 0;
    FitStatus status = FitStatus::invalid_input;
    std::string message;
    bool ok() const { return status == FitStatus::ok; }
};

// The p-value counts the interleavings of the two samples whose D reaches the observed one
// (as scipy.stats.ks_2samp(method="exact")), so it is exact for any sizes; the work is
// O(n_a n_b). Ties inside or across the samples are allowed for D; the p-value then assumes
// none (as scipy). Needs at least one finite value in each sample; a non-finite value is
// invalid input.
KsResult ks_two_sample(std::span<const double> a, std::span<const double> b);

} // namespace flowarrest::analysis
