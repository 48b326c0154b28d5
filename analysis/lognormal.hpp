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
    bool bounded_above = true; // false: no upper limit within the profile's search (below)
};
MeanInterval lognormal_mean_interval(const LognormalFit& fit, double confidence = 0.95);

// Profile-likelihood (likelihood-ratio) interval of the same mean: the values of
// theta = ln mean where 2 [l(fit) - max_s l(theta - s^2/2, s)] = chi^2_1(confidence), the
// interval Meeker & Escobar (Statistical Methods for Reliability Data, 1998, ch. 8) prefer to
// Wald's for small or heavily censored samples: it follows the likelihood's skew instead of
// assuming a parabola. Censored runs can leave the likelihood nearly flat towards long
// times; the upper limit is searched to profile_search_factor times the estimate, and when
// the profile stays above the threshold there, bounded_above = false and ok = false (the
// data bound the mean from below only). t and arrested are the data `fit` was fitted to.
inline constexpr double profile_search_factor = 1e3;
MeanInterval lognormal_mean_profile_interval(std::span<const double> t,
                                             std::span<const std::uint8_t> arrested,
                                             const LognormalFit& fit, double confidence = 0.95);

// Which interval the ensemble and the campaign put on a group's log-normal mean, and the
// fewest arrests a group needs to get one. One arrest does not determine a spread: the
// likelihood then rewards a small s through the lone density factor 1/s, bounded only by
// the gap between that arrest and the horizon, and both intervals come out narrow without
// cause (docs/statistics.md, "The interval of the log-normal mean").
enum class MeanIntervalMethod { wald, profile };
struct MeanIntervalOptions {
    MeanIntervalMethod method = MeanIntervalMethod::profile;
    long min_arrested = 1;
    double confidence = 0.95;
};
MeanInterval lognormal_mean_interval(std::span<const double> t,
                                     std::span<const std::uint8_t> arrested,
                                     const LognormalFit& fit, const MeanIntervalOptions& options);
std::string to_string(MeanIntervalMethod method); // "wald" or "profile"

// Checks shared by the fits: every t finite and > 0, flags the same length as t (or empty).
// Returns an empty string when the sample is usable, otherwise a sentence naming the entry.
std::string check_sample(std::span<const double> t, std::span<const std::uint8_t> arrested);

} // namespace flowarrest::analysis
