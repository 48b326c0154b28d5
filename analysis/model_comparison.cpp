#include "analysis/model_comparison.hpp"

#include "analysis/gsl_support.hpp"
#include "analysis/lognormal.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>

namespace flowarrest::analysis {

namespace {

struct Data {
    std::vector<double> t;
    std::vector<std::uint8_t> event;
    double x_min;
    long events() const {
        long k = 0;
        for (auto e : event)
            k += e;
        return k;
    }
};

// Pointwise log-likelihood of a truncated, censored law from its log-density and
// log-survival: event -> log f(t) - log S(x_min), censored -> log S(t) - log S(x_min).
using LogFn = std::function<double(double)>;
std::vector<double> pointwise(const Data& d, const LogFn& log_pdf, const LogFn& log_sf) {
    const double norm = log_sf(d.x_min);
    std::vector<double> out(d.t.size());
    for (std::size_t i = 0; i < d.t.size(); ++i)
        out[i] = (d.event[i] ? log_pdf(d.t[i]) : log_sf(d.t[i])) - norm;
    return out;
}

double total(const std::vector<double>& v) {
    double s = 0.0;
    for (double x : v)
        s += x;
    return std::isfinite(s) ? s : -std::numeric_limits<double>::infinity();
}

void finish(ModelFit& fit, const Data& d, const LogFn& log_pdf, const LogFn& log_sf) {
    fit.pointwise = pointwise(d, log_pdf, log_sf);
    fit.log_likelihood = total(fit.pointwise);
    fit.aic = 2.0 * static_cast<double>(fit.params.size()) - 2.0 * fit.log_likelihood;
    if (!std::isfinite(fit.log_likelihood)) {
        fit.status = FitStatus::degenerate;
        fit.message = "log-likelihood is not finite at the estimate";
        fit.log_likelihood = 0.0;
        fit.aic = 0.0;
        fit.pointwise.assign(d.t.size(), 0.0);
        return;
    }
    fit.status = FitStatus::ok;
}

// Maximises a two-parameter log-likelihood in unconstrained coordinates with NLopt BOBYQA.
std::vector<double> maximise(const std::function<double(const std::vector<double>&)>& ll,
                             std::vector<double> start, int& evaluations) {
    using Fn = std::function<double(const std::vector<double>&)>;
    nlopt::opt opt(nlopt::LN_BOBYQA, static_cast<unsigned>(start.size()));
    auto objective = [](unsigned n, const double* x, double*, void* data) {
        const double v = (*static_cast<const Fn*>(data))(std::vector<double>(x, x + n));
        return std::isfinite(v) ? -v : std::numeric_limits<double>::max();
    };
    Fn f = ll;
    opt.set_min_objective(objective, &f);
    opt.set_lower_bounds(std::vector<double>(start.size(), -700.0));
    opt.set_upper_bounds(std::vector<double>(start.size(), 700.0));
    opt.set_initial_step(std::vector<double>(start.size(), 0.3));
    opt.set_xtol_rel(1e-12);
    opt.set_maxeval(20000);
    double value = 0.0;
    try {
        opt.optimize(start, value);
    } catch (const nlopt::roundoff_limited&) {
        // start holds the best point found
    } catch (const std::exception&) {
    }
    evaluations = opt.get_numevals();
    return start;
}

ModelFit fit_lognormal_truncated(const Data& d) {
    ModelFit fit;
    fit.name = "lognormal";
    fit.param_names = {"m", "s"};
    const LognormalFit start = fit_lognormal_censored(d.t, d.event);
    if (start.status == FitStatus::invalid_input || (start.n_arrested == 0)) {
        fit.status = start.status;
        fit.message = start.message;
        return fit;
    }
    const double half_log_2pi = 0.5 * std::log(2.0 * std::numbers::pi);
    auto make = [&](double m, double s) {
        LogFn log_pdf = [=](double t) {
            const double z = (std::log(t) - m) / s;
            return -std::log(t) - std::log(s) - half_log_2pi - 0.5 * z * z;
        };
        LogFn log_sf = [=](double t) { return detail::log_normal_sf((std::log(t) - m) / s); };
        return std::pair{log_pdf, log_sf};
    };
    auto ll = [&](const std::vector<double>& x) {
        const auto [p, q] = make(x[0], std::exp(x[1]));
        return total(pointwise(d, p, q));
    };
    int evals = 0;
    const double s0 = start.s > 0.0 ? start.s : 1.0;
    const auto x = maximise(ll, {start.m, std::log(s0)}, evals);
    fit.params = {x[0], std::exp(x[1])};
    const auto [p, q] = make(fit.params[0], fit.params[1]);
    finish(fit, d, p, q);
    return fit;
}

ModelFit fit_exponential(const Data& d) {
    // lambda = events / sum (t - x_min): closed form with censoring and truncation.
    ModelFit fit;
    fit.name = "exponential";
    fit.param_names = {"lambda"};
    double exposure = 0.0;
    for (double t : d.t)
        exposure += t - d.x_min;
    const long events = d.events();
    if (!(exposure > 0.0) || events == 0) {
        fit.status = FitStatus::degenerate;
        fit.message = "no spread above x_min or no arrests: the rate is not determined";
        return fit;
    }
    const double lambda = static_cast<double>(events) / exposure;
    fit.params = {lambda};
    finish(
        fit, d, [=](double t) { return std::log(lambda) - lambda * t; },
        [=](double t) { return -lambda * t; });
    return fit;
}

ModelFit fit_power_law(const Data& d) {
    // alpha = 1 + events / sum ln(t / x_min) (Clauset et al. 2009, with censoring).
    ModelFit fit;
    fit.name = "power_law";
    fit.param_names = {"alpha"};
    double sum_log = 0.0;
    for (double t : d.t)
        sum_log += std::log(t / d.x_min);
    const long events = d.events();
    if (!(sum_log > 0.0) || events == 0) {
        fit.status = FitStatus::degenerate;
        fit.message = "every time equals x_min or no arrests: the exponent is not determined";
        return fit;
    }
    const double alpha = 1.0 + static_cast<double>(events) / sum_log;
    const double x_min = d.x_min;
    fit.params = {alpha};
    finish(
        fit, d,
        [=](double t) {
            return std::log(alpha - 1.0) - std::log(x_min) - alpha * std::log(t / x_min);
        },
        [=](double t) { return (1.0 - alpha) * std::log(t / x_min); });
    return fit;
}

ModelFit fit_stretched_exponential(const Data& d, double scale_guess) {
    ModelFit fit;
    fit.name = "stretched_exponential";
    fit.param_names = {"shape", "scale"};
    if (d.events() == 0) {
        fit.status = FitStatus::degenerate;
        fit.message = "no arrests";
        return fit;
    }
    auto make = [](double k, double lambda) {
        LogFn log_pdf = [=](double t) {
            return std::log(k / lambda) + (k - 1.0) * std::log(t / lambda) -
                   std::pow(t / lambda, k);
        };
        LogFn log_sf = [=](double t) { return -std::pow(t / lambda, k); };
        return std::pair{log_pdf, log_sf};
    };
    auto ll = [&](const std::vector<double>& x) {
        const auto [p, q] = make(std::exp(x[0]), std::exp(x[1]));
        return total(pointwise(d, p, q));
    };
    int evals = 0;
    const auto x = maximise(ll, {0.0, std::log(scale_guess)}, evals);
    fit.params = {std::exp(x[0]), std::exp(x[1])};
    const auto [p, q] = make(fit.params[0], fit.params[1]);
    finish(fit, d, p, q);
    return fit;
}

} // namespace

ModelComparison compare_heavy_tailed(std::span<const double> t,
                                     std::span<const std::uint8_t> arrested, double x_min) {
    detail::init_gsl();
    ModelComparison out;
    out.message = check_sample(t, arrested);
    if (!out.message.empty())
        return out;
    const double smallest = *std::min_element(t.begin(), t.end());
    out.x_min = x_min > 0.0 ? x_min : smallest;
    Data d;
    d.x_min = out.x_min;
    for (std::size_t i = 0; i < t.size(); ++i) {
        if (t[i] < out.x_min)
            continue;
        d.t.push_back(t[i]);
        d.event.push_back(arrested.empty() ? 1 : arrested[i]);
    }
    out.n_used = static_cast<long>(d.t.size());
    out.n_arrested = d.events();
    if (out.n_arrested < 2) {
        out.status = FitStatus::degenerate;
        out.message = "fewer than two arrests at or above x_min: nothing to compare";
        return out;
    }
    double mean = 0.0;
    for (double v : d.t)
        mean += v;
    mean /= static_cast<double>(d.t.size());

    out.fits.push_back(fit_lognormal_truncated(d));
    out.fits.push_back(fit_exponential(d));
    out.fits.push_back(fit_power_law(d));
    out.fits.push_back(fit_stretched_exponential(d, mean));
    const ModelFit& ln = out.fits[0];
    if (!ln.ok()) {
        out.status = ln.status;
        out.message = "log-normal fit failed: " + ln.message;
        return out;
    }
    const double n = static_cast<double>(d.t.size());
    for (std::size_t k = 1; k < out.fits.size(); ++k) {
        const ModelFit& alt = out.fits[k];
        if (!alt.ok())
            continue;
        LikelihoodRatio r;
        r.alternative = alt.name;
        double sum = 0.0, sum_sq = 0.0;
        for (std::size_t i = 0; i < d.t.size(); ++i) {
            const double diff = ln.pointwise[i] - alt.pointwise[i];
            sum += diff;
            sum_sq += diff * diff;
        }
        const double mean_diff = sum / n;
        const double variance = std::max(0.0, sum_sq / n - mean_diff * mean_diff);
        r.ratio = sum;
        if (variance > 0.0) {
            r.normalized_ratio = sum / std::sqrt(n * variance);
            r.p_value = std::erfc(std::abs(sum) / std::sqrt(2.0 * n * variance));
        } else {
            r.normalized_ratio = 0.0;
            r.p_value = 1.0; // identical pointwise likelihoods: no evidence either way
        }
        out.ratios.push_back(r);
    }
    out.status = FitStatus::ok;
    return out;
}

} // namespace flowarrest::analysis
