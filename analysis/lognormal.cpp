#include "analysis/lognormal.hpp"

#include "analysis/gsl_support.hpp"

#include <gsl/gsl_cdf.h>

#include <cmath>
#include <numbers>
#include <sstream>

namespace flowarrest::analysis {

namespace {

bool is_arrested(std::span<const std::uint8_t> arrested, std::size_t i) {
    return arrested.empty() || arrested[i] != 0;
}

struct Derivatives {
    double ll = 0;
    double g_m = 0, g_s = 0;             // gradient
    double h_mm = 0, h_ss = 0, h_ms = 0; // Hessian
};

// Log-likelihood with gradient and Hessian in (m, s) (Tobit model on y = ln t).
// Arrested:  l = -ln t - ln s - ln(2 pi)/2 - z^2/2,   z = (y - m)/s
// Censored:  l = ln Q(z); with lambda = phi(z)/Q(z) and lambda' = lambda (lambda - z):
//   dl/dm = lambda/s, dl/ds = lambda z/s, d2l/dm2 = -lambda'/s^2,
//   d2l/ds2 = -(lambda' z^2 + 2 lambda z)/s^2, d2l/dm ds = -(lambda' z + lambda)/s^2.
Derivatives derivatives(std::span<const double> t, std::span<const std::uint8_t> arrested, double m,
                        double s) {
    Derivatives d;
    const double half_log_2pi = 0.5 * std::log(2.0 * std::numbers::pi);
    const double s2 = s * s;
    for (std::size_t i = 0; i < t.size(); ++i) {
        const double y = std::log(t[i]);
        const double z = (y - m) / s;
        if (is_arrested(arrested, i)) {
            d.ll += -y - std::log(s) - half_log_2pi - 0.5 * z * z;
            d.g_m += z / s;
            d.g_s += (z * z - 1.0) / s;
            d.h_mm += -1.0 / s2;
            d.h_ss += (1.0 - 3.0 * z * z) / s2;
            d.h_ms += -2.0 * z / s2;
        } else {
            const double lambda = detail::normal_hazard(z);
            const double lambda_prime = lambda * (lambda - z);
            d.ll += detail::log_normal_sf(z);
            d.g_m += lambda / s;
            d.g_s += lambda * z / s;
            d.h_mm += -lambda_prime / s2;
            d.h_ss += -(lambda_prime * z * z + 2.0 * lambda * z) / s2;
            d.h_ms += -(lambda_prime * z + lambda) / s2;
        }
    }
    return d;
}

void fill_summary(LognormalFit& fit) {
    fit.aic = 4.0 - 2.0 * fit.log_likelihood;
    fit.mean = std::exp(fit.m + 0.5 * fit.s * fit.s);
    fit.variance = std::expm1(fit.s * fit.s) * std::exp(2.0 * fit.m + fit.s * fit.s);
    fit.median = std::exp(fit.m);
}

} // namespace

std::string check_sample(std::span<const double> t, std::span<const std::uint8_t> arrested) {
    if (t.empty())
        return "no arrest times";
    if (!arrested.empty() && arrested.size() != t.size())
        return "arrested flags (" + std::to_string(arrested.size()) + ") and times (" +
               std::to_string(t.size()) + ") differ in length";
    for (std::size_t i = 0; i < t.size(); ++i) {
        if (!std::isfinite(t[i]) || t[i] <= 0.0) {
            std::ostringstream os;
            os.precision(17);
            os << "time " << i + 1 << " is " << t[i] << "; times must be finite and > 0";
            return os.str();
        }
    }
    return "";
}

double lognormal_log_likelihood(std::span<const double> t, std::span<const std::uint8_t> arrested,
                                double m, double s) {
    detail::init_gsl();
    return derivatives(t, arrested, m, s).ll;
}

LognormalFit fit_lognormal_censored(std::span<const double> t,
                                    std::span<const std::uint8_t> arrested,
                                    const MleOptions& options) {
    detail::init_gsl();
    LognormalFit fit;
    fit.message = check_sample(t, arrested);
    if (!fit.message.empty())
        return fit;
    fit.n = static_cast<long>(t.size());

    double sum = 0.0;
    for (std::size_t i = 0; i < t.size(); ++i) {
        if (!is_arrested(arrested, i))
            continue;
        ++fit.n_arrested;
        sum += std::log(t[i]);
    }
    if (fit.n_arrested == 0) {
        fit.status = FitStatus::degenerate;
        fit.message = "every run is censored: the likelihood grows without bound as m -> inf";
        return fit;
    }
    const double mean_log = sum / static_cast<double>(fit.n_arrested);
    double sq = 0.0;
    for (std::size_t i = 0; i < t.size(); ++i)
        if (is_arrested(arrested, i))
            sq += (std::log(t[i]) - mean_log) * (std::log(t[i]) - mean_log);
    const double sd_log = std::sqrt(sq / static_cast<double>(fit.n_arrested));

    if (fit.n_arrested == fit.n) {
        // Closed form; observed information diag(n/s^2, 2n/s^2) at the optimum.
        fit.m = mean_log;
        fit.s = sd_log;
        if (!(fit.s > 0.0)) {
            fit.status = FitStatus::degenerate;
            fit.message = "all arrest times are equal: s = 0, the log-normal is degenerate";
            fit.s = 0.0;
            return fit;
        }
        const double nd = static_cast<double>(fit.n);
        fit.se_m = fit.s / std::sqrt(nd);
        fit.se_s = fit.s / std::sqrt(2.0 * nd);
        fit.cov_ms = 0.0;
        fit.log_likelihood = derivatives(t, arrested, fit.m, fit.s).ll;
        fill_summary(fit);
        fit.status = FitStatus::ok;
        fit.message = "closed form (no censoring)";
        return fit;
    }

    // Newton's method with backtracking from the arrested-only estimate. Censored runs pull
    // m up and s up, so the start is below the optimum and the likelihood is concave there.
    double m = mean_log;
    double s = sd_log > 0.0 ? sd_log : 1.0;
    Derivatives d = derivatives(t, arrested, m, s);
    bool converged = false;
    for (int it = 1; it <= options.max_iterations; ++it) {
        fit.iterations = it;
        const double det = d.h_mm * d.h_ss - d.h_ms * d.h_ms;
        double step_m, step_s;
        if (d.h_mm < 0.0 && det > 0.0) { // negative definite: Newton step -H^-1 g
            step_m = -(d.h_ss * d.g_m - d.h_ms * d.g_s) / det;
            step_s = -(-d.h_ms * d.g_m + d.h_mm * d.g_s) / det;
        } else { // otherwise a gradient step scaled by s^2 (the curvature scale)
            step_m = s * s * d.g_m / static_cast<double>(fit.n);
            step_s = s * s * d.g_s / static_cast<double>(fit.n);
        }
        double factor = 1.0;
        Derivatives trial;
        bool improved = false;
        for (int half = 0; half < 60; ++half, factor *= 0.5) {
            const double s_new = s + factor * step_s;
            if (!(s_new > 0.0))
                continue;
            trial = derivatives(t, arrested, m + factor * step_m, s_new);
            if (std::isfinite(trial.ll) && trial.ll >= d.ll) {
                improved = true;
                break;
            }
        }
        if (!improved) { // no ascent direction left: at the optimum to machine precision
            converged = true;
            break;
        }
        m += factor * step_m;
        s += factor * step_s;
        d = trial;
        const double change = std::max(std::abs(factor * step_m) / std::max(std::abs(m), 1.0),
                                       std::abs(factor * step_s) / s);
        if (change < options.tolerance) {
            converged = true;
            break;
        }
    }
    fit.m = m;
    fit.s = s;
    fit.log_likelihood = d.ll;
    const double det = d.h_mm * d.h_ss - d.h_ms * d.h_ms;
    if (!(d.h_mm < 0.0 && det > 0.0) || !std::isfinite(det)) {
        fit.status = FitStatus::degenerate;
        fit.message = "observed information is not positive definite at the estimate: the "
                      "data do not determine (m, s)";
        return fit;
    }
    // Covariance = (-H)^-1.
    fit.se_m = std::sqrt(-d.h_ss / det);
    fit.se_s = std::sqrt(-d.h_mm / det);
    fit.cov_ms = d.h_ms / det;
    fill_summary(fit);
    if (!converged) {
        fit.status = FitStatus::not_converged;
        fit.message = "Newton iteration reached max_iterations";
        return fit;
    }
    fit.status = FitStatus::ok;
    fit.message = "Newton, censored likelihood";
    return fit;
}

MeanInterval lognormal_mean_interval(const LognormalFit& fit, double confidence) {
    MeanInterval r;
    if (!fit.ok() || !(confidence > 0.0 && confidence < 1.0))
        return r;
    const double log_mean = fit.m + 0.5 * fit.s * fit.s;
    const double var =
        fit.se_m * fit.se_m + fit.s * fit.s * fit.se_s * fit.se_s + 2.0 * fit.s * fit.cov_ms;
    if (!(std::isfinite(var) && var >= 0.0))
        return r;
    const double z = gsl_cdf_ugaussian_Pinv(0.5 * (1.0 + confidence));
    const double half = z * std::sqrt(var);
    r.estimate = fit.mean; // e^(m + s^2/2), already in the fit
    r.low = std::exp(log_mean - half);
    r.high = std::exp(log_mean + half);
    r.ok = std::isfinite(r.estimate) && std::isfinite(r.high);
    return r;
}

} // namespace flowarrest::analysis
