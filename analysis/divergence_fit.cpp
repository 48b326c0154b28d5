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
        if (jac) {
            const double scale = rel ? 1.0 / (f * sigma[i]) : 1.0 / sigma[i];
            jac[0] = -u[1] * A * power / d * gap * scale;
            jac[1] = -A * power * std::log(d) * scale;
            jac[2] = A * power * scale;
            if (fit_t0)
                jac[3] = y_min * scale;
        }
        return rel ? (std::log(f) - std::log(y[i])) / sigma[i] : (f - y[i]) / sigma[i];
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

DivergenceFit fit_divergence(std::span<const double> mu, std::span<const double> tbar,
                             std::span<const double> lo, std::span<const double> hi,
                             const DivergenceOptions& options) {
    detail::init_gsl();
    DivergenceFit fit;
    fit.residuals = options.residuals;
    const std::size_t n = mu.size();
    if (tbar.size() != n) {
        fit.message = "mu and tbar differ in length";
        return fit;
    }
    if (lo.size() != hi.size() || (!lo.empty() && lo.size() != n)) {
        fit.message = "tbar_lo and tbar_hi must both be given for every point, or neither";
        return fit;
    }
    const std::size_t p = options.fix_t0 ? 3 : 4;
    if (n < p) {
        fit.message = "need at least " + std::to_string(p) + " points to fit " + std::to_string(p) +
                      " parameters (got " + std::to_string(n) + ")";
        return fit;
    }
    if (options.fix_t0 && !(std::isfinite(options.t0_value) && options.t0_value >= 0.0)) {
        fit.message = "fixed t0 must be finite and >= 0";
        return fit;
    }
    Problem problem;
    problem.residuals = options.residuals;
    problem.fit_t0 = !options.fix_t0;
    problem.t0_fixed = options.t0_value;
    fit.weighted = !lo.empty();
    const double z = detail::normal_quantile(0.5 + 0.5 * options.confidence);
    for (std::size_t i = 0; i < n; ++i) {
        if (!std::isfinite(mu[i])) {
            fit.message = point_message("mu", i, mu[i]);
            return fit;
        }
        if (!(std::isfinite(tbar[i]) && tbar[i] > 0.0)) {
            fit.message = point_message("tbar", i, tbar[i]) + "; it must be finite and > 0";
            return fit;
        }
        double sigma = 1.0;
        if (fit.weighted) {
            if (!(std::isfinite(lo[i]) && std::isfinite(hi[i]) && lo[i] > 0.0 && lo[i] < hi[i])) {
                fit.message = point_message("tbar_lo", i, lo[i]) + " and tbar_hi " +
                              std::to_string(hi[i]) + ": need 0 < tbar_lo < tbar_hi";
                return fit;
            }
            sigma = options.residuals == DivergenceResiduals::relative
                        ? (std::log(hi[i]) - std::log(lo[i])) / (2.0 * z)
                        : (hi[i] - lo[i]) / (2.0 * z);
        }
        problem.mu.push_back(mu[i]);
        problem.y.push_back(tbar[i]);
        problem.sigma.push_back(sigma);
    }
    const double mu_max = *std::max_element(mu.begin(), mu.end());
    const double mu_min = *std::min_element(mu.begin(), mu.end());
    const double span = mu_max - mu_min;
    if (!(span > 0.0)) {
        fit.message = "all mu are equal: the divergence point is not determined";
        return fit;
    }
    const double y_min = *std::min_element(tbar.begin(), tbar.end());
    if (options.fix_t0 && options.t0_value >= y_min) {
        fit.message = "fixed t0 must be below every tbar";
        return fit;
    }
    problem.mu_max = mu_max;
    problem.y_min = y_min;

    // Bounds: mu_c - max(mu) in [1e-12 max(1, |max mu|), 100 span], alpha in (0, alpha_max],
    // 0 <= t0 <= min(tbar).
    const double gap_min = 1e-12 * std::max(1.0, std::abs(mu_max));
    std::vector<double> lower{std::log(gap_min), 1e-8, -700.0};
    std::vector<double> upper{std::log(100.0 * span), options.alpha_max, 700.0};
    if (problem.fit_t0) {
        lower.push_back(0.0);
        upper.push_back(1.0);
    }

    // Start: scan mu_c (log-spaced gaps) and alpha; for each pair the model is linear in
    // (t0, A): solve that weighted least-squares problem (weights 1/tbar^2 approximate the
    // relative residuals, 1/sigma^2 are exact for linear ones) and keep the best chi^2.
    std::vector<double> best(p), x(p);
    double best_chi2 = std::numeric_limits<double>::max();
    for (int g = 0; g < 40; ++g) {
        const double gap = span * std::pow(10.0, -6.0 + 8.0 * g / 39.0);
        for (int a = 0; a < 30; ++a) {
            const double alpha = 0.05 * std::pow(options.alpha_max / 0.05, a / 29.0);
            double s_w = 0, s_u = 0, s_uu = 0, s_y = 0, s_uy = 0;
            for (std::size_t i = 0; i < n; ++i) {
                const double u = std::pow(mu_max + gap - problem.mu[i], -alpha);
                const double w = options.residuals == DivergenceResiduals::relative
                                     ? 1.0 / (problem.y[i] * problem.y[i])
                                     : 1.0 / (problem.sigma[i] * problem.sigma[i]);
                s_w += w;
                s_u += w * u;
                s_uu += w * u * u;
                s_y += w * problem.y[i];
                s_uy += w * u * problem.y[i];
            }
            double t0 = options.t0_value, A;
            if (problem.fit_t0) {
                const double det = s_w * s_uu - s_u * s_u;
                if (!(std::abs(det) > 0.0))
                    continue;
                t0 = std::clamp((s_uu * s_y - s_u * s_uy) / det, 0.0, 0.999 * y_min);
            }
            A = (s_uy - t0 * s_u) / s_uu;
            if (!(A > 0.0) || !std::isfinite(A))
                continue;
            x[0] = std::log(gap);
            x[1] = alpha;
            x[2] = std::clamp(std::log(A), lower[2], upper[2]);
            if (problem.fit_t0)
                x[3] = t0 / y_min;
            const double c = problem.chi2(x.data());
            if (c < best_chi2) {
                best_chi2 = c;
                best = x;
            }
        }
    }
    if (options.residuals == DivergenceResiduals::linear) {
        // Linear residuals weigh the largest tbar by orders of magnitude more than the rest,
        // which leaves a narrow valley that the scan can miss; the relative fit, whose
        // landscape is benign, is a second candidate start.
        DivergenceOptions relative = options;
        relative.residuals = DivergenceResiduals::relative;
        const DivergenceFit r = fit_divergence(mu, tbar, lo, hi, relative);
        if (r.ok()) {
            x[0] = std::log(r.mu_c - mu_max);
            x[1] = r.alpha;
            x[2] = std::log(r.A);
            if (problem.fit_t0)
                x[3] = r.t0 / y_min;
            const double c = problem.chi2(x.data());
            if (c < best_chi2) {
                best_chi2 = c;
                best = x;
            }
        }
    }
    if (best_chi2 == std::numeric_limits<double>::max()) {
        fit.status = FitStatus::degenerate;
        fit.message = "no starting point with A > 0: tbar does not grow towards larger mu";
        return fit;
    }

    // Bounded trust region (BOBYQA, Powell 2009).
    nlopt::opt opt(nlopt::LN_BOBYQA, static_cast<unsigned>(p));
    opt.set_lower_bounds(lower);
    opt.set_upper_bounds(upper);
    opt.set_min_objective(nlopt_objective, &problem);
    opt.set_xtol_rel(1e-12);
    opt.set_ftol_rel(1e-15);
    opt.set_maxeval(20000);
    std::vector<double> step{0.5, 0.25 * std::max(best[1], 0.1), 0.5};
    if (problem.fit_t0)
        step.push_back(0.1);
    opt.set_initial_step(step);
    std::vector<double> xb = best;
    double chi2_b = best_chi2;
    try {
        opt.optimize(xb, chi2_b);
    } catch (const nlopt::roundoff_limited&) {
        // Reached round-off: xb holds the best point found, which the polish refines.
    } catch (const std::exception&) { // any other NLopt failure: keep the scanned start
        xb = best;
        chi2_b = best_chi2;
    }
    fit.evaluations_trust_region = opt.get_numevals();

    // Levenberg-Marquardt polish (GSL, trust-region driver with the LM subproblem).
    gsl_multifit_nlinear_parameters params = gsl_multifit_nlinear_default_parameters();
    params.trs = gsl_multifit_nlinear_trs_lm;
    params.scale = gsl_multifit_nlinear_scale_more;
    std::unique_ptr<gsl_multifit_nlinear_workspace, WorkspaceDeleter> w(
        gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &params, n, p));
    gsl_multifit_nlinear_fdf fdf;
    fdf.f = gsl_f;
    fdf.df = gsl_df;
    fdf.fvv = nullptr;
    fdf.n = n;
    fdf.p = p;
    fdf.params = &problem;
    gsl_vector_view x0 = gsl_vector_view_array(xb.data(), p);
    std::vector<double> xf = xb;
    bool polished = false;
    std::string polish_note;
    if (w && gsl_multifit_nlinear_init(&x0.vector, &fdf, w.get()) == GSL_SUCCESS) {
        int info = 0;
        const int rc =
            gsl_multifit_nlinear_driver(500, 1e-14, 1e-14, 1e-14, nullptr, nullptr, &info, w.get());
        fit.iterations_lm = static_cast<int>(gsl_multifit_nlinear_niter(w.get()));
        const gsl_vector* xs = gsl_multifit_nlinear_position(w.get());
        std::vector<double> candidate(xs->data, xs->data + p);
        bool inside = true;
        for (std::size_t k = 0; k < p; ++k)
            inside = inside && candidate[k] >= lower[k] && candidate[k] <= upper[k];
        const double c = problem.chi2(candidate.data());
        if ((rc == GSL_SUCCESS || rc == GSL_EMAXITER || rc == GSL_ENOPROG) && inside &&
            c <= chi2_b * (1.0 + 1e-12)) {
            xf = candidate;
            polished = true;
        } else if (!inside) {
            polish_note = "; the LM polish left the bounds, so the trust-region optimum is kept";
        }
    }
    if (!polished && polish_note.empty())
        polish_note = "; the LM polish did not improve";

    fit.mu_c = problem.mu_c(xf.data());
    fit.alpha = xf[1];
    fit.A = std::exp(xf[2]);
    fit.t0 = problem.t0(xf.data());
    fit.chi2 = problem.chi2(xf.data());
    fit.dof = static_cast<int>(n) - static_cast<int>(p);
    fit.reduced_chi2 = fit.dof > 0 ? fit.chi2 / fit.dof : 0.0;

    // Covariance (J^T J)^-1 at the optimum, scaled by chi^2/dof when the errors' scale is
    // unknown (no intervals given), as scipy curve_fit with absolute_sigma=False.
    if (fit.dof > 0) {
        std::unique_ptr<gsl_matrix, MatrixDeleter> J(gsl_matrix_alloc(n, p));
        std::unique_ptr<gsl_matrix, MatrixDeleter> cov(gsl_matrix_alloc(p, p));
        gsl_vector_view xv = gsl_vector_view_array(xf.data(), p);
        gsl_df(&xv.vector, &problem, J.get());
        if (gsl_multifit_nlinear_covar(J.get(), 0.0, cov.get()) == GSL_SUCCESS) {
            const double scale = fit.weighted ? 1.0 : fit.reduced_chi2;
            double var[4] = {0, 0, 0, 0};
            bool finite = true;
            for (std::size_t k = 0; k < p; ++k) {
                var[k] = gsl_matrix_get(cov.get(), k, k) * scale;
                finite = finite && std::isfinite(var[k]) && var[k] >= 0.0;
            }
            if (finite) {
                // Back from internal coordinates by the delta method.
                fit.se_mu_c = (fit.mu_c - mu_max) * std::sqrt(var[0]);
                fit.se_alpha = std::sqrt(var[1]);
                fit.se_A = fit.A * std::sqrt(var[2]);
                fit.se_t0 = problem.fit_t0 ? y_min * std::sqrt(var[3]) : 0.0;
                fit.std_errors_defined = true;
            }
        }
    }
    // On a bound of mu_c or alpha, the data do not determine a divergence (t0 = 0 is a
    // legitimate boundary optimum and is not flagged).
    auto near = [](double v, double bound) {
        return std::abs(v - bound) <= 1e-9 * std::max(1.0, std::abs(bound));
    };
    const bool at_bound = near(xf[0], lower[0]) || near(xf[0], upper[0]) || near(xf[1], lower[1]) ||
                          near(xf[1], upper[1]);
    std::ostringstream os;
    os << to_string(options.residuals) << " residuals, "
       << (fit.weighted ? "weights from the intervals" : "unweighted")
       << (options.fix_t0 ? ", t0 fixed" : "") << polish_note;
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
    return fit;
}

} // namespace flowarrest::analysis

namespace flowarrest::analysis {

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
