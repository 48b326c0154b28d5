#pragma once
// Log-normal maximum-likelihood fit of arrest times with right-censoring.
//
// ln t ~ N(m, s^2). An arrested run contributes its density f(t); a run still flowing at its
// t_max (arrested = 0) contributes the survival function S(t_max) = Q((ln t_max - m) / s).
// Without censoring the MLE is closed-form: m = mean(ln t), s = population std of ln t.
#include "analysis/fit_status.hpp"

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace flowarrest::analysis {

struct MleOptions {
    int max_iterations = 200;
    double tolerance = 1e-12; // relative change of the parameters that ends Newton's iteration
};

// Parameters, their covariance from the observed information, and the log-likelihood of a
// two-parameter fit. Numbers are only meaningful when ok().
struct LognormalFit {
    double m = 0, s = 0;                       // mean and standard deviation of ln t
    double se_m = 0, se_s = 0, cov_ms = 0;     // from the inverse observed information
    double log_likelihood = 0;                 // of t (including the 1/t Jacobian), not of ln t
    double aic = 0;                            // 2 k - 2 log L, k = 2
    double mean = 0, variance = 0, median = 0; // of the fitted law: e^(m+s^2/2), ..., e^m
    long n = 0, n_arrested = 0;
    int iterations = 0;
    FitStatus status = FitStatus::invalid_input;
    std::string message;
    bool ok() const { return status == FitStatus::ok; }
};

// t: arrest times (or t_max of censored runs), > 0 and finite. arrested: 1 = arrested at t,
// 0 = still flowing at t (right-censored); empty means every run arrested.
LognormalFit fit_lognormal_censored(std::span<const double> t,
                                    std::span<const std::uint8_t> arrested = {},
                                    const MleOptions& options = {});

// Log-likelihood of (m, s) for the same data; used by model comparison and tests.
double lognormal_log_likelihood(std::span<const double> t, std::span<const std::uint8_t> arrested,
                                double m, double s);

// Confidence interval of the fitted law's mean e^(m + s^2/2): Wald on the log scale,
// ln mean +- z se with se^2 = var_m + s^2 var_s + 2 s cov_ms (delta method), so the limits are
// positive and skewed like the mean's sampling distribution. Unlike the mean of the arrested
// runs it accounts for the censored ones. Undefined (ok = false) when the fit failed.
struct MeanInterval {
    double estimate = 0, low = 0, high = 0;
    bool ok = false;
};
MeanInterval lognormal_mean_interval(const LognormalFit& fit, double confidence = 0.95);

// Checks shared by the fits: every t finite and > 0, flags the same length as t (or empty).
// Returns an empty string when the sample is usable, otherwise a sentence naming the entry.
std::string check_sample(std::span<const double> t, std::span<const std::uint8_t> arrested);

} // namespace flowarrest::analysis
