#include "analysis/lognormal.hpp"

#include "analysis/gsl_support.hpp"

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_errno.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <vector>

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

namespace {

// The data of one profile: logs taken once, flags expanded.
struct LogSample {
    std::vector<double> y;
    std::vector<std::uint8_t> arrested;
};

double log_likelihood_of_logs(const LogSample& d, double m, double s) {
    const double half_log_2pi = 0.5 * std::log(2.0 * std::numbers::pi);
    const double log_s = std::log(s);
    double ll = 0.0;
    for (std::size_t i = 0; i < d.y.size(); ++i) {
        const double z = (d.y[i] - m) / s;
        ll += d.arrested[i] ? -d.y[i] - log_s - half_log_2pi - 0.5 * z * z
                            : detail::log_normal_sf(z);
    }
    return ll;
}

// max over s of l(theta - s^2/2, s), in u = ln s: a coarse scan that brackets the maximum,
// then golden-section search inside the bracket. The scan's range reaches the s that alone
// would carry the mean's excess over the estimate (s^2/2 = theta - theta_hat).
double profile_log_likelihood(const LogSample& d, double theta, double theta_hat, double s_hat) {
    const auto g = [&](double u) {
        const double s = std::exp(u);
        const double ll = log_likelihood_of_logs(d, theta - 0.5 * s * s, s);
        return std::isfinite(ll) ? ll : -std::numeric_limits<double>::infinity();
    };
    const double u_lo = std::log(s_hat) - 6.0;
    const double u_hi =
        std::max(std::log(s_hat) + 3.0,
                 0.5 * std::log(2.0 * std::abs(theta - theta_hat) + s_hat * s_hat) + 2.0);
    constexpr int scan = 48;
    const double du = (u_hi - u_lo) / scan;
    int best = 0;
    double best_ll = -std::numeric_limits<double>::infinity();
    for (int k = 0; k <= scan; ++k) {
        const double v = g(u_lo + k * du);
        if (v > best_ll) {
            best_ll = v;
            best = k;
        }
    }
    double a = u_lo + std::max(best - 1, 0) * du, b = u_lo + std::min(best + 1, scan) * du;
    const double inv_phi = 0.5 * (std::sqrt(5.0) - 1.0);
    double c = b - inv_phi * (b - a), e = a + inv_phi * (b - a);
    double gc = g(c), ge = g(e);
    for (int it = 0; it < 60 && b - a > 1e-10; ++it) {
        if (gc > ge) {
            b = e;
            e = c;
            ge = gc;
            c = b - inv_phi * (b - a);
            gc = g(c);
        } else {
            a = c;
            c = e;
            gc = ge;
            e = a + inv_phi * (b - a);
            ge = g(e);
        }
    }
    return std::max({best_ll, gc, ge});
}

struct ProfileRoot {
    const LogSample* data;
    double theta_hat, s_hat, ll_hat, threshold;
};

// 2 [l_hat - l_p(theta)] - chi^2: negative inside the interval, positive outside.
double profile_excess(double theta, void* params) {
    const auto* p = static_cast<const ProfileRoot*>(params);
    return 2.0 * (p->ll_hat - profile_log_likelihood(*p->data, theta, p->theta_hat, p->s_hat)) -
           p->threshold;
}

// The limit on one side (direction +1 or -1): steps out from the estimate, doubling, until the
// profile crosses the threshold or the search bound; then Brent's method on the crossing.
// Returns false when the profile does not cross within the bound.
bool profile_limit(ProfileRoot& root, double first_step, int direction, double& limit) {
    double inside = root.theta_hat, step = first_step, outside = 0.0;
    const double reach = std::log(profile_search_factor);
    bool crossed = false;
    while (step <= 2.0 * reach) {
        const double trial = root.theta_hat + direction * std::min(step, reach);
        if (profile_excess(trial, &root) > 0.0) {
            outside = trial;
            crossed = true;
            break;
        }
        inside = trial;
        if (step >= reach)
            break;
        step *= 2.0;
    }
    if (!crossed)
        return false;
    return detail::brent_root([&root](double theta) { return profile_excess(theta, &root); },
                              inside, outside, 0.0, 1e-10, limit);
}

} // namespace

MeanInterval lognormal_mean_profile_interval(std::span<const double> t,
                                             std::span<const std::uint8_t> arrested,
                                             const LognormalFit& fit, double confidence) {
    detail::init_gsl();
    MeanInterval r;
    if (!fit.ok() || !(confidence > 0.0 && confidence < 1.0) || !check_sample(t, arrested).empty())
        return r;
    LogSample data;
    for (std::size_t i = 0; i < t.size(); ++i) {
        data.y.push_back(std::log(t[i]));
        data.arrested.push_back(is_arrested(arrested, i) ? 1 : 0);
    }
    ProfileRoot root{&data, fit.m + 0.5 * fit.s * fit.s, fit.s,
                     log_likelihood_of_logs(data, fit.m, fit.s),
                     gsl_cdf_chisq_Pinv(confidence, 1.0)};
    // First step: the Wald half-width when it is usable, which the limit is usually near.
    const double var =
        fit.se_m * fit.se_m + fit.s * fit.s * fit.se_s * fit.se_s + 2.0 * fit.s * fit.cov_ms;
    const double first =
        std::isfinite(var) && var > 0.0 ? std::clamp(std::sqrt(var), 1e-3, 1.0) : 0.1;
    double low = 0.0, high = 0.0;
    const bool has_low = profile_limit(root, first, -1, low);
    r.bounded_above = profile_limit(root, first, +1, high);
    r.estimate = fit.mean;
    r.low = has_low ? std::exp(low) : 0.0;
    r.high = r.bounded_above ? std::exp(high) : 0.0;
    r.ok = has_low && r.bounded_above && std::isfinite(r.estimate) && std::isfinite(r.high) &&
           r.low <= r.estimate && r.estimate <= r.high;
    return r;
}

MeanInterval lognormal_mean_interval(std::span<const double> t,
                                     std::span<const std::uint8_t> arrested,
                                     const LognormalFit& fit, const MeanIntervalOptions& options) {
    if (fit.n_arrested < options.min_arrested)
        return MeanInterval{};
    return options.method == MeanIntervalMethod::profile
               ? lognormal_mean_profile_interval(t, arrested, fit, options.confidence)
               : lognormal_mean_interval(fit, options.confidence);
}

std::string to_string(MeanIntervalMethod method) {
    return method == MeanIntervalMethod::profile ? "profile" : "wald";
}

} // namespace flowarrest::analysis
