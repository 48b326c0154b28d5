#pragma once
// Kaplan-Meier estimate of the survival function C(t_c) = P(t_c > t) with right-censoring,
// and a pointwise confidence band from Greenwood's variance.
#include "analysis/fit_status.hpp"

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace flowarrest::analysis {

enum class BandTransform {
    log_log, // exp(-exp(log(-log S) +- z se)): stays in [0, 1] (Kalbfleisch-Prentice; lifelines)
    linear,  // S +- z sqrt(Var), clipped to [0, 1]
};

struct SurvivalOptions {
    double confidence = 0.95;
    BandTransform transform = BandTransform::log_log;
};

// One row per distinct arrest time. At a time shared by arrests and censorings, the censored
// runs count as at risk (the usual convention).
struct SurvivalCurve {
    std::vector<double> t;         // distinct arrest times, increasing
    std::vector<long> at_risk;     // runs with time >= t
    std::vector<long> arrested;    // arrests at t
    std::vector<double> survival;  // S(t) just after t
    std::vector<double> std_error; // Greenwood: S sqrt(sum d / (n (n - d)))
    std::vector<double> lower, upper;
    FitStatus status = FitStatus::invalid_input;
    std::string message;
    bool ok() const { return status == FitStatus::ok; }
};

SurvivalCurve kaplan_meier(std::span<const double> t, std::span<const std::uint8_t> arrested = {},
                           const SurvivalOptions& options = {});

} // namespace flowarrest::analysis
