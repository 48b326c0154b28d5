#pragma once
// Power-law divergence of the mean arrest time, tbar_c - t_0 = A (mu_c - mu)^(-alpha)
// (the paper's Eq. 1), fitted the paper's way: a bounded trust-region minimisation (NLopt
// BOBYQA) followed by a Levenberg-Marquardt polish (GSL multifit_nlinear).
#include "analysis/fit_status.hpp"

#include <cstddef>
#include <limits>
#include <span>
#include <string>
#include <vector>

namespace flowarrest::analysis {

enum class DivergenceResiduals {
    relative, // (ln model - ln tbar) / sigma_ln: every decade of tbar counts alike (default)
    linear,   // (model - tbar) / sigma: dominated by the largest tbar, nearest mu_c
};
const char* to_string(DivergenceResiduals r);

struct DivergenceOptions {
    DivergenceResiduals residuals = DivergenceResiduals::relative;
    bool fix_t0 = false; // hold t_0 at t0_value instead of fitting it
    double t0_value = 0.0;
    // When t0 is fitted: the range it is fitted in, [t0_min, t0_max] (t0 <= min tbar always).
    // A measured bracket of t0 (the collapse from the dilute start lies between its strain
    // rate's peak and the end of its compaction, repro/collapse_time.sh) is a constraint, and
    // the profiles of mu_c and alpha minimise over t0 within it: between holding t0 at one
    // value and leaving it free.
    double t0_min = 0.0;
    double t0_max = std::numeric_limits<double>::infinity();
    bool t0_ranged() const {
        return t0_min != 0.0 || t0_max != std::numeric_limits<double>::infinity();
    }
    // Hold mu_c at mu_c_value (above every mu) and fit alpha, t0 and A only: the exponent
    // given a critical point measured another way (the steady-flow mu_1 of the critical
    // state, say), when the points do not reach close enough to mu_c to place it themselves.
    bool fix_mu_c = false;
    double mu_c_value = 0.0;
    double confidence = 0.95; // level of the (tbar_lo, tbar_hi) intervals that set the weights
    // An asymmetric interval (the profile likelihood's of a censored mean, say) weighs a
    // residual by the side the model lies on: (tbar_hi - tbar) / z above the point,
    // (tbar - tbar_lo) / z below (the PDG's and Barlow's simplest treatment of asymmetric
    // errors). false: one sigma per point, the interval's length / 2z.
    bool side_errors = false;
    double alpha_max = 20.0;  // upper bound of alpha (lower bound 0)
};

struct DivergenceFit {
    double mu_c = 0, alpha = 0, t0 = 0, A = 0;
    // Standard errors: from the Jacobian at the optimum; scaled by the reduced chi^2 when no
    // intervals were given (unknown scale of errors), absolute when they were.
    double se_mu_c = 0, se_alpha = 0, se_t0 = 0, se_A = 0;
    bool std_errors_defined = false; // false when no degree of freedom is left
    double chi2 = 0, reduced_chi2 = 0;
    int dof = 0;
    bool weighted = false;
    DivergenceResiduals residuals = DivergenceResiduals::relative;
    int evaluations_trust_region = 0, iterations_lm = 0;
    FitStatus status = FitStatus::invalid_input;
    std::string message;
    bool ok() const { return status == FitStatus::ok; }
};

// mu: stress ratios, all distinct; tbar: mean arrest times > 0; tbar_lo, tbar_hi: optional
// confidence limits (both or neither), lo < tbar < hi.
DivergenceFit fit_divergence(std::span<const double> mu, std::span<const double> tbar,
                             std::span<const double> tbar_lo = {},
                             std::span<const double> tbar_hi = {},
                             const DivergenceOptions& options = {});

// Profile-likelihood interval of mu_c: the values of mu_c at which chi^2, minimised over
// alpha, t0 and A with mu_c held, rises delta_chi2 above its minimum (z^2 = 3.84 at 95% when
// the intervals are absolute errors; times the reduced chi^2 to scale them as the PDG does).
// Near the divergence chi^2 is far from quadratic in mu_c -- mu_c cannot fall below the
// largest mu, and above it chi^2 rises slowly -- so this interval is asymmetric, and it covers
// the truth where the symmetric z se does not (docs/statistics.md).
struct MuCProfile {
    double low = 0, high = 0;
    bool low_at_bound = false; // chi^2 stays below the threshold down to mu_c = max(mu)
    bool high_open = false;    // ... up to mu_c = max(mu) + 100 (max mu - min mu): no upper limit
    int evaluations = 0;       // profile points computed
    FitStatus status = FitStatus::invalid_input;
    std::string message;
    bool ok() const { return status == FitStatus::ok; }
};
// fit: the result of fit_divergence on the same points and options (its optimum starts the
// walk outwards).
MuCProfile profile_mu_c(std::span<const double> mu, std::span<const double> tbar,
                        std::span<const double> tbar_lo, std::span<const double> tbar_hi,
                        const DivergenceFit& fit, double delta_chi2,
                        const DivergenceOptions& options = {});

// Profile-likelihood interval of alpha: the alphas at which chi^2, minimised over mu_c, t0 and
// A with alpha held (over t0 and A when mu_c is held too, fix_mu_c), rises delta_chi2 above
// its minimum. alpha, mu_c and t0 trade against one another -- a larger alpha fits as well
// with a larger mu_c and t0 -- and t0 >= 0 is a bound, so chi^2 is far from quadratic in
// alpha and the z se of the linearised fit misplaces both limits (docs/statistics.md).
struct AlphaProfile {
    double low = 0, high = 0;
    bool low_at_bound = false; // chi^2 stays below the threshold down to alpha = 0 (low = 0)
    bool high_open = false;    // ... up to options.alpha_max: no upper limit
    int evaluations = 0;
    FitStatus status = FitStatus::invalid_input;
    std::string message;
    bool ok() const { return status == FitStatus::ok; }
};
AlphaProfile profile_alpha(std::span<const double> mu, std::span<const double> tbar,
                           std::span<const double> tbar_lo, std::span<const double> tbar_hi,
                           const DivergenceFit& fit, double delta_chi2,
                           const DivergenceOptions& options = {});

// Points past the divergence (docs/statistics.md, "Points past the divergence"). Above mu_c
// few runs arrest, and those that do arrest early, so the mean of the arrested runs falls
// again; one such point makes the monotone model fit badly everywhere. A point is excluded
//  - when fewer than min_arrested_fraction of its runs arrested (arrested_fraction given), or
//  - when it lies above the ratio of the largest tbar of the points left (tbar falls past it).
struct DivergenceScreenOptions {
    double min_arrested_fraction = 0.5; // in [0, 1]; 0 turns the first test off
};
struct DivergenceScreen {
    std::vector<std::size_t> kept;     // indices into the input, in input order
    std::vector<std::size_t> excluded; // likewise
    std::vector<std::string> reasons;  // one per excluded index
};
// arrested_fraction: empty, or one value in [0, 1] per point.
DivergenceScreen screen_past_divergence(std::span<const double> mu, std::span<const double> tbar,
                                        std::span<const double> arrested_fraction = {},
                                        const DivergenceScreenOptions& options = {});

// The model itself, for plotting and tests.
double divergence_model(double mu, double mu_c, double alpha, double t0, double A);

} // namespace flowarrest::analysis
