#pragma once
// Where a binary outcome changes along a control parameter: a logistic boundary fitted by
// maximum likelihood, with profile-likelihood intervals.
//
// Each run i at x_i (an applied stress ratio) has an outcome y_i: 1 on the low side (arrested
// by a horizon T; still decelerating when it stopped), 0 on the high side. The model is
//   P(y = 1 | x) = 1 / (1 + exp((x - x50) / w)),   w > 0,
// x50 the midpoint (half the runs on each side) and w the width. It is the jamming
// probability's analysis (O'Hern, Silbert, Liu & Nagel, PRE 68, 011306, 2003): a transition
// that sharpens with system size has w falling with N, and the midpoints of several sizes
// extrapolate to the large-system threshold. Intervals are the likelihood ratio's: the x50
// (or w) where 2 [max ln L - max ln L with it held] = chi^2_1(confidence), the other
// parameter re-fitted; an interval that does not close within the search is open.
#include "analysis/fit_status.hpp"

#include <cstdint>
#include <span>
#include <string>

namespace flowarrest::analysis {

struct BoundaryOptions {
    double confidence = 0.95;
    int max_iterations = 200;
    double tolerance = 1e-12; // Newton's step on the scaled parameters that ends the fit
    // The limits are searched over this many ranges of x beyond the data on each side (x50),
    // and from 1e-4 to this many ranges (w); a limit not reached there is open.
    double search_ranges = 4.0;
};

struct BoundaryFit {
    double x50 = 0, width = 0;
    double x50_low = 0, x50_high = 0; // profile-likelihood limits, when not open
    double width_low = 0, width_high = 0;
    bool x50_low_open = false, x50_high_open = false;
    bool width_low_open = false, width_high_open = false;
    double log_likelihood = 0;  // at the estimate
    long n = 0, n_low_side = 0; // runs, and runs with outcome 1
    int iterations = 0;
    FitStatus status = FitStatus::invalid_input;
    std::string message;
    bool ok() const { return status == FitStatus::ok; }
};

// x: finite; outcome: 0 or 1, one per x. Degenerate (no estimate) when every outcome is the
// same, when the outcomes are separated by x (a step: the likelihood grows without bound as
// w -> 0; the message says where), or when the outcome does not fall with x (the estimate
// of 1/w is <= 0).
BoundaryFit fit_logistic_boundary(std::span<const double> x, std::span<const std::uint8_t> outcome,
                                  const BoundaryOptions& options = {});

// ln L of (x50, w) for the same data; for tests.
double logistic_boundary_log_likelihood(std::span<const double> x,
                                        std::span<const std::uint8_t> outcome, double x50,
                                        double width);

} // namespace flowarrest::analysis
