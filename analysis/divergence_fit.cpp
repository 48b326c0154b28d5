#include "analysis/divergence_fit.hpp"

#include "analysis/gsl_support.hpp"

#include <gsl/gsl_blas.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <gsl/gsl_vector.h>
#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <sstream>
#include <vector>

namespace flowarrest::analysis {

const char* to_string(DivergenceResiduals r) {
    return r == DivergenceResiduals::relative ? "relative" : "linear";
}

double divergence_model(double mu, double mu_c, double alpha, double t0, double A) {
    return t0 + A * std::pow(mu_c - mu, -alpha);
}

namespace {

// Internal parameters u = (ln(mu_c - max mu), alpha, ln A[, t0 / min tbar]), so that every
// coordinate is O(1) for the isotropic trust region, mu_c can approach max(mu) by decades,
// and A can span decades.
struct Problem {
    std::vector<double> mu, y, sigma;
    std::vector<double> sigma_above; // with side errors: sigma when the model lies above y
                                     // (sigma then holds the one below); else empty
    DivergenceResiduals residuals;
    bool fit_t0;
    double t0_fixed;
    double mu_max, y_min;
    std::size_t p() const { return fit_t0 ? 4 : 3; }
    double mu_c(const double* u) const { return mu_max + std::exp(u[0]); }
    double t0(const double* u) const { return fit_t0 ? u[3] * y_min : t0_fixed; }

    // Residual i and, if jac != nullptr, its gradient in u (length p).
    double residual(std::size_t i, const double* u, double* jac) const {
        const double gap = std::exp(u[0]);
        const double d = (mu_max - mu[i]) + gap;
        const double A = std::exp(u[2]);
        const double power = std::pow(d, -u[1]);
        const double f = t0(u) + A * power;
        const bool rel = residuals == DivergenceResiduals::relative;
        const double s = !sigma_above.empty() && f > y[i] ? sigma_above[i] : sigma[i];
        if (jac) {
            const double scale = rel ? 1.0 / (f * s) : 1.0 / s;
            jac[0] = -u[1] * A * power / d * gap * scale;
            jac[1] = -A * power * std::log(d) * scale;
            jac[2] = A * power * scale;
            if (fit_t0)
                jac[3] = y_min * scale;
        }
        return rel ? (std::log(f) - std::log(y[i])) / s : (f - y[i]) / s;
    }
    double chi2(const double* u) const {
        double sum = 0.0;
        for (std::size_t i = 0; i < mu.size(); ++i) {
            const double r = residual(i, u, nullptr);
            sum += r * r;
        }
        return std::isfinite(sum) ? sum : std::numeric_limits<double>::max();
    }
};

double nlopt_objective(unsigned n, const double* x, double* grad, void* data) {
    const auto* problem = static_cast<const Problem*>(data);
    if (grad)
        std::fill(grad, grad + n, 0.0); // BOBYQA is derivative-free; never asked
    return problem->chi2(x);
}

int gsl_f(const gsl_vector* x, void* data, gsl_vector* f) {
    const auto* problem = static_cast<const Problem*>(data);
    for (std::size_t i = 0; i < problem->mu.size(); ++i)
        gsl_vector_set(f, i, problem->residual(i, gsl_vector_const_ptr(x, 0), nullptr));
    return GSL_SUCCESS;
}

int gsl_df(const gsl_vector* x, void* data, gsl_matrix* J) {
    const auto* problem = static_cast<const Problem*>(data);
    double row[4];
    for (std::size_t i = 0; i < problem->mu.size(); ++i) {
        problem->residual(i, gsl_vector_const_ptr(x, 0), row);
        for (std::size_t k = 0; k < problem->p(); ++k)
            gsl_matrix_set(J, i, k, row[k]);
    }
    return GSL_SUCCESS;
}

struct WorkspaceDeleter {
    void operator()(gsl_multifit_nlinear_workspace* w) const { gsl_multifit_nlinear_free(w); }
};
struct MatrixDeleter {
    void operator()(gsl_matrix* m) const { gsl_matrix_free(m); }
};

std::string point_message(const char* what, std::size_t i, double value) {
    std::ostringstream os;
    os.precision(17);
    os << what << " of point " << i + 1 << " is " << value;
    return os.str();
}

} // namespace

namespace {

// The problem in internal coordinates with its bounds, or why the points cannot be fitted.
struct FitSetup {
    Problem problem;
    std::vector<double> lower, upper;
    bool weighted = false;
    std::string error; // not empty: the points cannot be fitted, and why
};

FitSetup set_up_problem(std::span<const double> mu, std::span<const double> tbar,
                        std::span<const double> lo, std::span<const double> hi,
                        const DivergenceOptions& options) {
    FitSetup setup;
    const std::size_t n = mu.size();
    if (tbar.size() != n) {
        setup.error = "mu and tbar differ in length";
        return setup;
    }
    if (lo.size() != hi.size() || (!lo.empty() && lo.size() != n)) {
        setup.error = "tbar_lo and tbar_hi must both be given for every point, or neither";
        return setup;
    }
    const std::size_t p = std::size_t{4} - (options.fix_t0 ? 1U : 0U) - (options.fix_mu_c ? 1U : 0U);
    if (n < p) {
        setup.error = "need at least " + std::to_string(p) + " points to fit " + std::to_string(p) +
                      " parameters (got " + std::to_string(n) + ")";
        return setup;
    }
    if (options.fix_t0 && !(std::isfinite(options.t0_value) && options.t0_value >= 0.0)) {
        setup.error = "fixed t0 must be finite and >= 0";
        return setup;
    }
    const bool t0_ranged = options.t0_ranged();
    if (t0_ranged && options.fix_t0) {
        setup.error = "t0 is either held or fitted in a range, not both";
        return setup;
    }
    if (t0_ranged && !(std::isfinite(options.t0_min) && options.t0_min >= 0.0 &&
                       options.t0_max > options.t0_min)) {
        std::ostringstream os;
        os.precision(17);
        os << "t0's range [" << options.t0_min << ", " << options.t0_max
           << "] must have 0 <= t0_min < t0_max";
        setup.error = os.str();
        return setup;
    }
    Problem& problem = setup.problem;
    problem.residuals = options.residuals;
    problem.fit_t0 = !options.fix_t0;
    problem.t0_fixed = options.t0_value;
    setup.weighted = !lo.empty();
    const double z = detail::normal_quantile(0.5 + 0.5 * options.confidence);
    for (std::size_t i = 0; i < n; ++i) {
        if (!std::isfinite(mu[i])) {
            setup.error = point_message("mu", i, mu[i]);
            return setup;
        }
        if (!(std::isfinite(tbar[i]) && tbar[i] > 0.0)) {
            setup.error = point_message("tbar", i, tbar[i]) + "; it must be finite and > 0";
            return setup;
        }
        double sigma = 1.0;
        const bool rel = options.residuals == DivergenceResiduals::relative;
        if (setup.weighted) {
            if (!(std::isfinite(lo[i]) && std::isfinite(hi[i]) && lo[i] > 0.0 && lo[i] < hi[i])) {
                setup.error = point_message("tbar_lo", i, lo[i]) + " and tbar_hi " +
                              std::to_string(hi[i]) + ": need 0 < tbar_lo < tbar_hi";
                return setup;
            }
            sigma = rel ? (std::log(hi[i]) - std::log(lo[i])) / (2.0 * z)
                        : (hi[i] - lo[i]) / (2.0 * z);
            if (options.side_errors) {
                if (!(lo[i] < tbar[i] && tbar[i] < hi[i])) {
                    setup.error = point_message("tbar", i, tbar[i]) +
                                  " lies outside its interval: side errors need "
                                  "tbar_lo < tbar < tbar_hi";
                    return setup;
                }
                sigma = rel ? (std::log(tbar[i]) - std::log(lo[i])) / z : (tbar[i] - lo[i]) / z;
                problem.sigma_above.push_back(rel ? (std::log(hi[i]) - std::log(tbar[i])) / z
                                                  : (hi[i] - tbar[i]) / z);
            }
        }
        problem.mu.push_back(mu[i]);
        problem.y.push_back(tbar[i]);
        problem.sigma.push_back(sigma);
    }
    const double mu_max = *std::max_element(mu.begin(), mu.end());
    const double mu_min = *std::min_element(mu.begin(), mu.end());
    const double span = mu_max - mu_min;
    if (!(span > 0.0)) {
        setup.error = "all mu are equal: the divergence point is not determined";
        return setup;
    }
    const double y_min = *std::min_element(tbar.begin(), tbar.end());
    if (options.fix_t0 && options.t0_value >= y_min) {
        setup.error = "fixed t0 must be below every tbar";
        return setup;
    }
    if (!options.fix_t0 && options.t0_min >= y_min) {
        std::ostringstream os;
        os.precision(17);
        os << "t0's range starts at " << options.t0_min << ", not below every tbar (smallest "
           << y_min << ")";
        setup.error = os.str();
        return setup;
    }
    if (options.fix_mu_c && !(std::isfinite(options.mu_c_value) && options.mu_c_value > mu_max)) {
        std::ostringstream os;
        os.precision(17);
        os << "fixed mu_c " << options.mu_c_value << " must lie above every mu (largest "
           << mu_max << ")";
        setup.error = os.str();
        return setup;
    }
    problem.mu_max = mu_max;
    problem.y_min = y_min;

    // Bounds: mu_c - max(mu) in [1e-12 max(1, |max mu|), 100 span], alpha in (0, alpha_max],
    // max(0, t0_min) <= t0 <= min(min(tbar), t0_max).
    const double gap_min = 1e-12 * std::max(1.0, std::abs(mu_max));
    setup.lower = {std::log(gap_min), 1e-8, -700.0};
    setup.upper = {std::log(100.0 * span), options.alpha_max, 700.0};
    if (problem.fit_t0) {
        setup.lower.push_back(options.t0_min / y_min);
        setup.upper.push_back(std::min(1.0, options.t0_max / y_min));
    }
    return setup;
}

// The first step of t0 / min(tbar) for BOBYQA: 0.1, or a quarter of its range when that is
// narrower (BOBYQA needs twice its step between the bounds).
double t0_step(const FitSetup& setup) {
    return std::min(0.1, 0.25 * (setup.upper[3] - setup.lower[3]));
}

// A point in internal coordinates and its chi^2 (max(): none found).
struct Candidate {
    std::vector<double> x;
    double chi2 = std::numeric_limits<double>::max();
    void consider(const std::vector<double>& y, double c) {
        if (c < chi2) {
            chi2 = c;
            x = y;
        }
    }
};

// One (gap mu_c - max(mu), alpha) of the start's scan: the model is linear in (t0, A), so
// solve that weighted least-squares problem (weights 1/tbar^2 approximate the relative
// residuals, 1/sigma^2 are exact for linear ones) and offer the point to `best`.
void scan_point(const FitSetup& setup, const DivergenceOptions& options, double gap, double alpha,
                Candidate& best) {
    const Problem& problem = setup.problem;
    const std::size_t n = problem.mu.size();
    double s_w = 0, s_u = 0, s_uu = 0, s_y = 0, s_uy = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const double u = std::pow(problem.mu_max + gap - problem.mu[i], -alpha);
        // With side errors the start uses their mean (the optimiser picks the side).
        const double sig = problem.sigma_above.empty()
                               ? problem.sigma[i]
                               : 0.5 * (problem.sigma[i] + problem.sigma_above[i]);
        const double w = options.residuals == DivergenceResiduals::relative
                             ? 1.0 / (problem.y[i] * problem.y[i])
                             : 1.0 / (sig * sig);
        s_w += w;
        s_u += w * u;
        s_uu += w * u * u;
        s_y += w * problem.y[i];
        s_uy += w * u * problem.y[i];
    }
    double t0 = options.t0_value;
    if (problem.fit_t0) {
        const double det = s_w * s_uu - s_u * s_u;
        if (!(std::abs(det) > 0.0))
            return;
        const double t0_low = setup.lower[3] * problem.y_min;
        const double t0_high = std::min(0.999, setup.upper[3]) * problem.y_min;
        t0 = std::clamp((s_uu * s_y - s_u * s_uy) / det, t0_low, std::max(t0_low, t0_high));
    }
    const double A = (s_uy - t0 * s_u) / s_uu;
    if (!(A > 0.0) || !std::isfinite(A))
        return;
    std::vector<double> x(problem.p());
    x[0] = std::log(gap);
    x[1] = alpha;
    x[2] = std::clamp(std::log(A), setup.lower[2], setup.upper[2]);
    if (problem.fit_t0)
        x[3] = t0 / problem.y_min;
    best.consider(x, problem.chi2(x.data()));
}

// For one gap, every alpha of the scan.
void scan_alphas_at_gap(const FitSetup& setup, const DivergenceOptions& options, double gap,
                        Candidate& best) {
    for (int a = 0; a < 30; ++a)
        scan_point(setup, options, gap, 0.05 * std::pow(options.alpha_max / 0.05, a / 29.0), best);
}

// The scan's gaps: 1e-6 to 100 spans of mu, log-spaced.
double scan_gap(const Problem& problem, int g) {
    const double span = problem.mu_max - *std::min_element(problem.mu.begin(), problem.mu.end());
    return span * std::pow(10.0, -6.0 + 8.0 * g / 39.0);
}

// Start: scan mu_c (log-spaced gaps) and alpha, keep the best chi^2.
Candidate scan_start(const FitSetup& setup, const DivergenceOptions& options) {
    Candidate best;
    for (int g = 0; g < 40; ++g)
        scan_alphas_at_gap(setup, options, scan_gap(setup.problem, g), best);
    return best;
}

// chi^2 minimised over the internal coordinates not in `held` (those keep start's values) by
// BOBYQA from start. Every caller leaves at least two coordinates free (BOBYQA needs two):
// profile_alpha refuses mu_c and t0 both held.
struct ProfilePoint {
    std::vector<double> x;
    double chi2 = std::numeric_limits<double>::max();
};
struct HeldCoordinates {
    const Problem* problem;
    std::vector<double> full;
    std::vector<std::size_t> free; // indices into full that the optimiser moves
};
double held_objective(unsigned n, const double* v, double* grad, void* data) {
    auto* held = static_cast<HeldCoordinates*>(data);
    if (grad)
        std::fill(grad, grad + n, 0.0);
    for (std::size_t k = 0; k < held->free.size(); ++k)
        held->full[held->free[k]] = v[k];
    return held->problem->chi2(held->full.data());
}

ProfilePoint minimise_held(const FitSetup& setup, const Candidate& start,
                           const std::vector<bool>& held_mask) {
    const Problem& problem = setup.problem;
    HeldCoordinates held{&problem, start.x, {}};
    std::vector<double> lower, upper, v, step;
    for (std::size_t k = 0; k < problem.p(); ++k) {
        if (held_mask[k])
            continue;
        held.free.push_back(k);
        lower.push_back(setup.lower[k]);
        upper.push_back(setup.upper[k]);
        v.push_back(std::clamp(start.x[k], setup.lower[k], setup.upper[k]));
        // The trust region's own first steps (as in trust_region): NLopt's default scales
        // them to the bounds, which for ln A (+-700) is a useless first step.
        step.push_back(k == 0   ? 0.5
                       : k == 1 ? 0.25 * std::max(start.x[1], 0.1)
                       : k == 2 ? 0.5
                                : t0_step(setup));
    }
    ProfilePoint out{start.x, start.chi2};
    nlopt::opt opt(nlopt::LN_BOBYQA, static_cast<unsigned>(held.free.size()));
    opt.set_lower_bounds(lower);
    opt.set_upper_bounds(upper);
    opt.set_min_objective(held_objective, &held);
    opt.set_xtol_rel(1e-10);
    opt.set_ftol_rel(1e-13);
    opt.set_maxeval(5000);
    opt.set_initial_step(step);
    double c = start.chi2;
    try {
        opt.optimize(v, c);
    } catch (const nlopt::roundoff_limited&) {
    } catch (const std::exception&) {
        return out;
    }
    if (c < start.chi2) {
        for (std::size_t k = 0; k < held.free.size(); ++k)
            out.x[held.free[k]] = v[k];
        out.chi2 = c;
    }
    return out;
}

// The chi^2 of the model at ln(mu_c - max mu) = log_gap, minimised over (alpha, ln A[, t0])
// from the better of `warm` and the alpha scan at that gap. x: the full internal vector.
ProfilePoint profile_at(const FitSetup& setup, const DivergenceOptions& options, double log_gap,
                        const std::vector<double>& warm) {
    const Problem& problem = setup.problem;
    Candidate start;
    std::vector<double> x = warm;
    x[0] = log_gap;
    start.consider(x, problem.chi2(x.data()));
    scan_alphas_at_gap(setup, options, std::exp(log_gap), start);
    start.x[0] = log_gap; // the scan's ln(exp(log_gap)) may differ in the last bit
    std::vector<bool> held(problem.p(), false);
    held[0] = true;
    return minimise_held(setup, start, held);
}

// The chi^2 at alpha held, minimised over (ln(mu_c - max mu), ln A[, t0]) -- over (ln A[, t0])
// when mu_c is held too (fix_mu_c: warm[0] is its gap) -- from the better of `warm` and the
// scan of gaps at that alpha.
ProfilePoint profile_alpha_at(const FitSetup& setup, const DivergenceOptions& options,
                              double alpha, const std::vector<double>& warm) {
    const Problem& problem = setup.problem;
    Candidate start;
    std::vector<double> x = warm;
    x[1] = alpha;
    start.consider(x, problem.chi2(x.data()));
    if (options.fix_mu_c) {
        scan_point(setup, options, std::exp(warm[0]), alpha, start);
        start.x[0] = warm[0];
    } else {
        for (int g = 0; g < 40; ++g)
            scan_point(setup, options, scan_gap(problem, g), alpha, start);
    }
    start.x[1] = alpha;
    std::vector<bool> held(problem.p(), false);
    held[1] = true;
    held[0] = options.fix_mu_c;
    return minimise_held(setup, start, held);
}

// Bounded trust region (BOBYQA, Powell 2009) from the start.
Candidate trust_region(const FitSetup& setup, const Candidate& start, int& evaluations) {
    const std::size_t p = setup.problem.p();
    nlopt::opt opt(nlopt::LN_BOBYQA, static_cast<unsigned>(p));
    opt.set_lower_bounds(setup.lower);
    opt.set_upper_bounds(setup.upper);
    opt.set_min_objective(nlopt_objective, const_cast<Problem*>(&setup.problem));
    opt.set_xtol_rel(1e-12);
    opt.set_ftol_rel(1e-15);
    opt.set_maxeval(20000);
    std::vector<double> step{0.5, 0.25 * std::max(start.x[1], 0.1), 0.5};
    if (setup.problem.fit_t0)
        step.push_back(t0_step(setup));
    opt.set_initial_step(step);
    Candidate result = start;
    try {
        opt.optimize(result.x, result.chi2);
    } catch (const nlopt::roundoff_limited&) {
        // Reached round-off: the point holds the best found, which the polish refines.
    } catch (const std::exception&) { // any other NLopt failure: keep the scanned start
        result = start;
    }
    evaluations = opt.get_numevals();
    return result;
}

// GSL's Levenberg-Marquardt (trust-region driver with the LM subproblem, More scaling) from
// x0 on the residuals fdf; the end point, and whether the driver converged (or stopped at its
// iteration limit or for lack of progress, whose point is still usable).
struct LmResult {
    std::vector<double> x;
    bool usable = false;
    int iterations = 0;
};
LmResult run_lm(gsl_multifit_nlinear_fdf& fdf, std::vector<double> x0) {
    LmResult out;
    gsl_multifit_nlinear_parameters params = gsl_multifit_nlinear_default_parameters();
    params.trs = gsl_multifit_nlinear_trs_lm;
    params.scale = gsl_multifit_nlinear_scale_more;
    std::unique_ptr<gsl_multifit_nlinear_workspace, WorkspaceDeleter> w(
        gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &params, fdf.n, fdf.p));
    gsl_vector_view start = gsl_vector_view_array(x0.data(), fdf.p);
    if (!w || gsl_multifit_nlinear_init(&start.vector, &fdf, w.get()) != GSL_SUCCESS)
        return out;
    int info = 0;
    const int rc =
        gsl_multifit_nlinear_driver(500, 1e-14, 1e-14, 1e-14, nullptr, nullptr, &info, w.get());
    out.iterations = static_cast<int>(gsl_multifit_nlinear_niter(w.get()));
    const gsl_vector* xs = gsl_multifit_nlinear_position(w.get());
    out.x.assign(xs->data, xs->data + fdf.p);
    out.usable = rc == GSL_SUCCESS || rc == GSL_EMAXITER || rc == GSL_ENOPROG;
    return out;
}

// Levenberg-Marquardt polish of the trust-region optimum; keeps that optimum unless the
// polish stays inside the bounds and does not worsen chi^2.
std::vector<double> lm_polish(const FitSetup& setup, const Candidate& from, int& iterations,
                              std::string& note) {
    const Problem& problem = setup.problem;
    gsl_multifit_nlinear_fdf fdf;
    fdf.f = gsl_f;
    fdf.df = gsl_df;
    fdf.fvv = nullptr;
    fdf.n = problem.mu.size();
    fdf.p = problem.p();
    fdf.params = const_cast<Problem*>(&problem);
    const LmResult lm = run_lm(fdf, from.x);
    iterations = lm.iterations;
    if (lm.x.empty()) {
        note = "; the LM polish did not improve";
        return from.x;
    }
    bool inside = true;
    for (std::size_t k = 0; k < lm.x.size(); ++k)
        inside = inside && lm.x[k] >= setup.lower[k] && lm.x[k] <= setup.upper[k];
    if (lm.usable && inside && problem.chi2(lm.x.data()) <= from.chi2 * (1.0 + 1e-12))
        return lm.x;
    note = inside ? "; the LM polish did not improve"
                  : "; the LM polish left the bounds, so the trust-region optimum is kept";
    return from.x;
}

// Covariance (J^T J)^-1 at the optimum, scaled by chi^2/dof when the errors' scale is
// unknown (no intervals given), as scipy curve_fit with absolute_sigma=False; back from
// internal coordinates by the delta method.
// held_mu_c: mu_c is not a parameter (its column of J is left out and its error is 0).
void set_standard_errors(const FitSetup& setup, std::vector<double> xf, DivergenceFit& fit,
                         bool held_mu_c = false) {
    const Problem& problem = setup.problem;
    const std::size_t n = problem.mu.size(), p = problem.p();
    const std::size_t first = held_mu_c ? 1 : 0, q = p - first;
    if (fit.dof <= 0)
        return;
    std::unique_ptr<gsl_matrix, MatrixDeleter> J(gsl_matrix_alloc(n, q));
    std::unique_ptr<gsl_matrix, MatrixDeleter> cov(gsl_matrix_alloc(q, q));
    double row[4];
    for (std::size_t i = 0; i < n; ++i) {
        problem.residual(i, xf.data(), row);
        for (std::size_t k = first; k < p; ++k)
            gsl_matrix_set(J.get(), i, k - first, row[k]);
    }
    if (gsl_multifit_nlinear_covar(J.get(), 0.0, cov.get()) != GSL_SUCCESS)
        return;
    const double scale = fit.weighted ? 1.0 : fit.reduced_chi2;
    double var[4] = {0, 0, 0, 0};
    for (std::size_t k = first; k < p; ++k) {
        var[k] = gsl_matrix_get(cov.get(), k - first, k - first) * scale;
        if (!(std::isfinite(var[k]) && var[k] >= 0.0))
            return;
    }
    fit.se_mu_c = (fit.mu_c - problem.mu_max) * std::sqrt(var[0]);
    fit.se_alpha = std::sqrt(var[1]);
    fit.se_A = fit.A * std::sqrt(var[2]);
    fit.se_t0 = problem.fit_t0 ? problem.y_min * std::sqrt(var[3]) : 0.0;
    fit.std_errors_defined = true;
}

// On a bound of mu_c or alpha, the data do not determine a divergence (t0 = 0 is a
// legitimate boundary optimum and is not flagged).
void set_verdict(const FitSetup& setup, const std::vector<double>& xf,
                 const DivergenceOptions& options, const std::string& polish_note,
                 DivergenceFit& fit) {
    auto near = [](double v, double bound) {
        return std::abs(v - bound) <= 1e-9 * std::max(1.0, std::abs(bound));
    };
    const auto& lower = setup.lower;
    const auto& upper = setup.upper;
    const bool mu_c_at_bound =
        !options.fix_mu_c && (near(xf[0], lower[0]) || near(xf[0], upper[0]));
    const bool at_bound = mu_c_at_bound || near(xf[1], lower[1]) || near(xf[1], upper[1]);
    std::ostringstream os;
    os << to_string(options.residuals) << " residuals, "
       << (fit.weighted ? "weights from the intervals" : "unweighted")
       << (options.fix_t0 ? ", t0 fixed" : "") << (options.fix_mu_c ? ", mu_c fixed" : "");
    if (!options.fix_t0 && options.t0_ranged())
        os << ", t0 in [" << options.t0_min << ", " << options.t0_max << "]";
    os << polish_note;
    if (!fit.std_errors_defined)
        os << "; standard errors undefined (" << fit.dof << " degrees of freedom)";
    if (at_bound) {
        os << "; the optimum is on a bound of mu_c or alpha: the data do not determine a "
              "divergence";
        fit.status = FitStatus::degenerate;
    } else {
        fit.status = FitStatus::ok;
    }
    fit.message = os.str();
}

// The residuals with ln(mu_c - max mu) held: GSL sees (alpha, ln A[, t0]) only.
struct HeldProblem {
    const Problem* problem;
    double log_gap;
    void full(const gsl_vector* x, double* out) const {
        out[0] = log_gap;
        for (std::size_t k = 0; k + 1 < problem->p(); ++k)
            out[k + 1] = gsl_vector_get(x, k);
    }
};
int gsl_f_held(const gsl_vector* x, void* data, gsl_vector* f) {
    const auto* held = static_cast<const HeldProblem*>(data);
    double u[4];
    held->full(x, u);
    for (std::size_t i = 0; i < held->problem->mu.size(); ++i)
        gsl_vector_set(f, i, held->problem->residual(i, u, nullptr));
    return GSL_SUCCESS;
}
int gsl_df_held(const gsl_vector* x, void* data, gsl_matrix* J) {
    const auto* held = static_cast<const HeldProblem*>(data);
    double u[4], row[4];
    held->full(x, u);
    for (std::size_t i = 0; i < held->problem->mu.size(); ++i) {
        held->problem->residual(i, u, row);
        for (std::size_t k = 0; k + 1 < held->problem->p(); ++k)
            gsl_matrix_set(J, i, k, row[k + 1]);
    }
    return GSL_SUCCESS;
}

// Levenberg-Marquardt polish of the held fit (as lm_polish): kept when it stays inside the
// bounds and does not worsen chi^2; otherwise BOBYQA's optimum stands (t0 on a bound, say).
std::vector<double> lm_polish_held(const FitSetup& setup, const std::vector<double>& from,
                                   int& iterations) {
    const Problem& problem = setup.problem;
    HeldProblem held{&problem, from[0]};
    gsl_multifit_nlinear_fdf fdf;
    fdf.f = gsl_f_held;
    fdf.df = gsl_df_held;
    fdf.fvv = nullptr;
    fdf.n = problem.mu.size();
    fdf.p = problem.p() - 1;
    fdf.params = &held;
    const LmResult lm = run_lm(fdf, std::vector<double>(from.begin() + 1, from.end()));
    iterations = lm.iterations;
    if (lm.x.empty())
        return from;
    std::vector<double> candidate{from[0]};
    candidate.insert(candidate.end(), lm.x.begin(), lm.x.end());
    bool inside = true;
    for (std::size_t k = 1; k < candidate.size(); ++k)
        inside = inside && candidate[k] >= setup.lower[k] && candidate[k] <= setup.upper[k];
    if (lm.usable && inside &&
        problem.chi2(candidate.data()) <= problem.chi2(from.data()) * (1.0 + 1e-12))
        return candidate;
    return from;
}

// mu_c held at options.mu_c_value: chi^2 minimised over (alpha, ln A[, t0]) at that gap (the
// profile's inner problem, BOBYQA from the alpha scan, then the LM polish); errors of those
// parameters only.
DivergenceFit fit_with_mu_c_held(const FitSetup& setup, const DivergenceOptions& options,
                                 DivergenceFit fit) {
    const Problem& problem = setup.problem;
    const double log_gap = std::log(options.mu_c_value - problem.mu_max);
    std::vector<double> warm{log_gap, 1.0, std::log(problem.y_min)};
    if (problem.fit_t0)
        warm.push_back(std::clamp(0.5, setup.lower[3], setup.upper[3]));
    const ProfilePoint held = profile_at(setup, options, log_gap, warm);
    if (!(held.chi2 < std::numeric_limits<double>::max())) {
        fit.status = FitStatus::degenerate;
        fit.message = "no starting point with A > 0: tbar does not grow towards larger mu";
        return fit;
    }
    const std::vector<double> x = lm_polish_held(setup, held.x, fit.iterations_lm);
    const std::size_t n = problem.mu.size(), p = problem.p();
    fit.mu_c = options.mu_c_value;
    fit.alpha = x[1];
    fit.A = std::exp(x[2]);
    fit.t0 = problem.t0(x.data());
    fit.chi2 = problem.chi2(x.data());
    fit.dof = static_cast<int>(n) - static_cast<int>(p - 1);
    fit.reduced_chi2 = fit.dof > 0 ? fit.chi2 / fit.dof : 0.0;
    set_standard_errors(setup, x, fit, true);
    fit.se_mu_c = 0.0;
    set_verdict(setup, x, options, "", fit);
    return fit;
}

} // namespace

DivergenceFit fit_divergence(std::span<const double> mu, std::span<const double> tbar,
                             std::span<const double> lo, std::span<const double> hi,
                             const DivergenceOptions& options) {
    detail::init_gsl();
    DivergenceFit fit;
    fit.residuals = options.residuals;
    const FitSetup setup = set_up_problem(mu, tbar, lo, hi, options);
    fit.weighted = setup.weighted;
    if (!setup.error.empty()) {
        fit.message = setup.error;
        return fit;
    }
    const Problem& problem = setup.problem;
    if (options.fix_mu_c)
        return fit_with_mu_c_held(setup, options, fit);
    Candidate start = scan_start(setup, options);
    if (options.residuals == DivergenceResiduals::linear) {
        // Linear residuals weigh the largest tbar by orders of magnitude more than the rest,
        // which leaves a narrow valley that the scan can miss; the relative fit, whose
        // landscape is benign, is a second candidate start.
        DivergenceOptions relative = options;
        relative.residuals = DivergenceResiduals::relative;
        const DivergenceFit r = fit_divergence(mu, tbar, lo, hi, relative);
        if (r.ok()) {
            std::vector<double> x{std::log(r.mu_c - problem.mu_max), r.alpha, std::log(r.A)};
            if (problem.fit_t0)
                x.push_back(r.t0 / problem.y_min);
            start.consider(x, problem.chi2(x.data()));
        }
    }
    if (start.chi2 == std::numeric_limits<double>::max()) {
        fit.status = FitStatus::degenerate;
        fit.message = "no starting point with A > 0: tbar does not grow towards larger mu";
        return fit;
    }
    const Candidate optimum = trust_region(setup, start, fit.evaluations_trust_region);
    std::string polish_note;
    const std::vector<double> xf = lm_polish(setup, optimum, fit.iterations_lm, polish_note);

    const std::size_t n = problem.mu.size(), p = problem.p();
    fit.mu_c = problem.mu_c(xf.data());
    fit.alpha = xf[1];
    fit.A = std::exp(xf[2]);
    fit.t0 = problem.t0(xf.data());
    fit.chi2 = problem.chi2(xf.data());
    fit.dof = static_cast<int>(n) - static_cast<int>(p);
    fit.reduced_chi2 = fit.dof > 0 ? fit.chi2 / fit.dof : 0.0;
    set_standard_errors(setup, xf, fit);
    set_verdict(setup, xf, options, polish_note, fit);
    return fit;
}

} // namespace flowarrest::analysis

namespace flowarrest::analysis {

namespace {

// One limit of a profile interval: from the optimum `best` outwards (direction -1 or +1) in
// steps of step(inside) until the profile chi^2 passes the threshold or `bound` is reached
// (open: returns bound), then bisection to `tolerance`. at(value, warm) is the profile point.
template <class At, class Step>
double walk_to_threshold(At at, Step step, double best, std::vector<double> warm,
                         double direction, double bound, double threshold, double tolerance,
                         bool& open, int& evaluations) {
    double inside = best;
    for (;;) {
        double next = inside + direction * step(inside);
        if (direction * (next - bound) >= 0)
            next = bound;
        const ProfilePoint pp = at(next, warm);
        ++evaluations;
        if (pp.chi2 > threshold) {
            double outside = next;
            while (std::abs(outside - inside) > tolerance) {
                const double mid = 0.5 * (inside + outside);
                const ProfilePoint pm = at(mid, warm);
                ++evaluations;
                if (pm.chi2 > threshold) {
                    outside = mid;
                } else {
                    inside = mid;
                    warm = pm.x;
                }
            }
            return 0.5 * (inside + outside);
        }
        warm = pp.x;
        inside = next;
        if (next == bound) {
            open = true;
            return bound;
        }
    }
}

// The checks both profiles share; the problem set up, or why not (out's status and message).
template <class Profile>
bool profile_setup(std::span<const double> mu, std::span<const double> tbar,
                   std::span<const double> lo, std::span<const double> hi, const DivergenceFit& fit,
                   double delta_chi2, const DivergenceOptions& options, FitSetup& setup,
                   std::vector<double>& best, Profile& out) {
    if (!fit.ok()) {
        out.status = fit.status;
        out.message = "no fit to profile: " + fit.message;
        return false;
    }
    if (!(delta_chi2 > 0.0 && std::isfinite(delta_chi2))) {
        out.message = "delta_chi2 must be finite and > 0";
        return false;
    }
    setup = set_up_problem(mu, tbar, lo, hi, options);
    if (!setup.error.empty()) {
        out.message = setup.error;
        return false;
    }
    const Problem& problem = setup.problem;
    best = {std::log(fit.mu_c - problem.mu_max), fit.alpha, std::log(fit.A)};
    if (problem.fit_t0)
        best.push_back(fit.t0 / problem.y_min);
    return true;
}

} // namespace

MuCProfile profile_mu_c(std::span<const double> mu, std::span<const double> tbar,
                        std::span<const double> lo, std::span<const double> hi,
                        const DivergenceFit& fit, double delta_chi2,
                        const DivergenceOptions& options) {
    detail::init_gsl();
    MuCProfile out;
    if (options.fix_mu_c) {
        out.message = "mu_c is held (fix_mu_c): there is no profile of it";
        return out;
    }
    FitSetup setup;
    std::vector<double> best;
    if (!profile_setup(mu, tbar, lo, hi, fit, delta_chi2, options, setup, best, out))
        return out;
    const Problem& problem = setup.problem;
    const ProfilePoint at_best = profile_at(setup, options, best[0], best);
    const double threshold = std::min(problem.chi2(best.data()), at_best.chi2) + delta_chi2;
    ++out.evaluations;
    // In ln(gap), steps of 0.5, bisection to 1e-5 (relative gap).
    auto at = [&](double log_gap, const std::vector<double>& warm) {
        return profile_at(setup, options, log_gap, warm);
    };
    auto step = [](double) { return 0.5; };
    const double g_low = walk_to_threshold(at, step, best[0], at_best.x, -1.0, setup.lower[0],
                                           threshold, 1e-5, out.low_at_bound, out.evaluations);
    const double g_high = walk_to_threshold(at, step, best[0], at_best.x, +1.0, setup.upper[0],
                                            threshold, 1e-5, out.high_open, out.evaluations);
    out.low = out.low_at_bound ? problem.mu_max : problem.mu_max + std::exp(g_low);
    out.high = problem.mu_max + std::exp(g_high);
    out.status = FitStatus::ok;
    std::ostringstream os;
    os << "profile of chi^2 + " << delta_chi2
       << (out.low_at_bound ? "; no lower limit above max(mu)" : "")
       << (out.high_open ? "; no upper limit within 100 spans of mu" : "");
    out.message = os.str();
    return out;
}

AlphaProfile profile_alpha(std::span<const double> mu, std::span<const double> tbar,
                           std::span<const double> lo, std::span<const double> hi,
                           const DivergenceFit& fit, double delta_chi2,
                           const DivergenceOptions& options) {
    detail::init_gsl();
    AlphaProfile out;
    FitSetup setup;
    std::vector<double> best;
    if (options.fix_mu_c && options.fix_t0) {
        out.message = "mu_c and t0 are both held: alpha's profile would leave A alone free; "
                      "use the standard error";
        return out;
    }
    if (!profile_setup(mu, tbar, lo, hi, fit, delta_chi2, options, setup, best, out))
        return out;
    const Problem& problem = setup.problem;
    const ProfilePoint at_best = profile_alpha_at(setup, options, best[1], best);
    const double threshold = std::min(problem.chi2(best.data()), at_best.chi2) + delta_chi2;
    ++out.evaluations;
    // Steps of a fifth of alpha (at least 0.05: alpha's profile is often flat for decades
    // above the optimum, where t0 and mu_c grow with it), bisection to 1e-6 max(1, alpha).
    auto at = [&](double alpha, const std::vector<double>& warm) {
        return profile_alpha_at(setup, options, alpha, warm);
    };
    auto step = [](double alpha) { return std::max(0.05, 0.2 * alpha); };
    const double tolerance = 1e-6 * std::max(1.0, fit.alpha);
    out.low = walk_to_threshold(at, step, best[1], at_best.x, -1.0, setup.lower[1], threshold,
                                tolerance, out.low_at_bound, out.evaluations);
    out.high = walk_to_threshold(at, step, best[1], at_best.x, +1.0, setup.upper[1], threshold,
                                 tolerance, out.high_open, out.evaluations);
    if (out.low_at_bound)
        out.low = 0.0;
    out.status = FitStatus::ok;
    std::ostringstream os;
    os << "profile of chi^2 + " << delta_chi2
       << (out.low_at_bound ? "; no lower limit above alpha = 0" : "")
       << (out.high_open ? "; no upper limit up to alpha_max" : "");
    out.message = os.str();
    return out;
}

DivergenceScreen screen_past_divergence(std::span<const double> mu, std::span<const double> tbar,
                                        std::span<const double> arrested_fraction,
                                        const DivergenceScreenOptions& options) {
    const std::size_t n = mu.size();
    std::vector<bool> out(n, false);
    std::vector<std::string> why(n);
    const bool fractions = arrested_fraction.size() == n;
    for (std::size_t i = 0; i < n && fractions; ++i)
        if (arrested_fraction[i] < options.min_arrested_fraction) {
            out[i] = true;
            char text[160];
            std::snprintf(text, sizeof text,
                          "%.0f%% of its runs arrested (< %.0f%%): the mean of the arrested "
                          "runs says where the group is not",
                          100.0 * arrested_fraction[i], 100.0 * options.min_arrested_fraction);
            why[i] = text;
        }
    // The peak of tbar among the points left; every point at a larger ratio lies past it.
    std::size_t peak = n;
    for (std::size_t i = 0; i < n; ++i)
        if (!out[i] && (peak == n || tbar[i] > tbar[peak]))
            peak = i;
    for (std::size_t i = 0; i < n && peak < n; ++i)
        if (!out[i] && mu[i] > mu[peak]) {
            out[i] = true;
            char text[160];
            std::snprintf(text, sizeof text,
                          "tbar = %.6g falls below the largest, %.6g at mu = %.6g: past the "
                          "divergence",
                          tbar[i], tbar[peak], mu[peak]);
            why[i] = text;
        }
    DivergenceScreen screen;
    for (std::size_t i = 0; i < n; ++i) {
        if (out[i]) {
            screen.excluded.push_back(i);
            screen.reasons.push_back(why[i]);
        } else {
            screen.kept.push_back(i);
        }
    }
    return screen;
}

} // namespace flowarrest::analysis
