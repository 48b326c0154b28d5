#pragma once
// The heavy-tailed laws the paper compares the log-normal against, each fitted by maximum
// likelihood on the times t >= x_min (normalised on [x_min, inf), as Alstott et al. 2014,
// the "powerlaw" package the paper used), with right-censoring through the survival
// function, and Vuong's normalised log-likelihood ratio of the log-normal against each.
//
// Laws (densities before truncation at x_min):
//   lognormal              f = exp(-(ln t - m)^2 / (2 s^2)) / (t s sqrt(2 pi))
//   exponential            f = lambda exp(-lambda t)
//   power_law              f = (alpha - 1) / x_min (t / x_min)^(-alpha)   (t >= x_min)
//   stretched_exponential  Weibull, S = exp(-(t / scale)^shape)
#include "analysis/fit_status.hpp"

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace flowarrest::analysis {

struct ModelFit {
    std::string name;
    std::vector<std::string> param_names;
    std::vector<double> params;
    double log_likelihood = 0;
    double aic = 0;
    std::vector<double> pointwise; // log-likelihood of each used time, in input order
    FitStatus status = FitStatus::invalid_input;
    std::string message;
    bool ok() const { return status == FitStatus::ok; }
};

struct LikelihoodRatio {
    std::string alternative;
    double ratio = 0;            // R = sum (l_lognormal - l_alternative); > 0 favours log-normal
    double normalized_ratio = 0; // R / (sigma sqrt(n)), sigma the std of pointwise differences
    double p_value = 1;          // two-sided, erfc(|R| / sqrt(2 n sigma^2)) (Vuong 1989)
};

struct ModelComparison {
    double x_min = 0;
    long n_used = 0, n_arrested = 0;
    std::vector<ModelFit>
        fits; // lognormal first, then exponential, power_law, stretched_exponential
    std::vector<LikelihoodRatio> ratios; // log-normal against each alternative that fitted
    FitStatus status = FitStatus::invalid_input;
    std::string message;
    bool ok() const { return status == FitStatus::ok; }
};

// x_min <= 0 uses the smallest time (the whole sample).
ModelComparison compare_heavy_tailed(std::span<const double> t,
                                     std::span<const std::uint8_t> arrested = {},
                                     double x_min = 0.0);

} // namespace flowarrest::analysis
