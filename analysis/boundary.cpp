#include "analysis/boundary.hpp"

#include "analysis/gsl_support.hpp"

#include <gsl/gsl_cdf.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

namespace flowarrest::analysis {

namespace {

// The data on a scaled axis z = (x - x_min) / range, so that every search works in units of
// the data's span. With b = range / w and c = (x50 - x_min) / range, eta = b (z - c) and
// -ln L = sum softplus(eta) - (1 - y) eta.
struct Scaled {
    std::vector<double> z;
    std::vector<double> not_low; // 1 - y
    double x_min = 0, range = 1;
};

// ln(1 + e^eta) without overflow, and its derivative e^eta / (1 + e^eta).
double softplus(double eta) {
    return eta > 0 ? eta + std::log1p(std::exp(-eta)) : std::log1p(std::exp(eta));
}
double logistic(double eta) { return 1.0 / (1.0 + std::exp(-eta)); }

// -ln L with eta_i = a + b z_i.
double nll_linear(const Scaled& d, double a, double b) {
    double s = 0;
    for (std::size_t i = 0; i < d.z.size(); ++i) {
        const double eta = a + b * d.z[i];
        s += softplus(eta) - d.not_low[i] * eta;
    }
    return s;
}

// Minimises a convex function of one variable by Newton's method with halving, from x, kept
// at or above `floor` (projected). f returns the value and fills its first two derivatives.
template <class F>
double minimise_convex(F f, double x, double floor, int max_iterations, double tolerance) {
    double g = 0, h = 0;
    double value = f(x, g, h);
    for (int it = 0; it < max_iterations; ++it) {
        double step = h > 0 ? -g / h : -g;
        double trial = std::max(floor, x + step);
        double g2 = 0, h2 = 0;
        double v2 = f(trial, g2, h2);
        for (int halvings = 0; halvings < 60 && !(v2 <= value); ++halvings) {
            step *= 0.5;
            trial = std::max(floor, x + step);
            v2 = f(trial, g2, h2);
        }
        if (!(v2 <= value))
            break;
        const double moved = std::abs(trial - x);
        x = trial;
        value = v2;
        g = g2;
        h = h2;
        if (moved <= tolerance * (1.0 + std::abs(x)))
            break;
    }
    return value;
}

// -ln L minimised along one line of the parameters, eta_i = k_i t + e_i, over t >= floor, from
// t_start: convex in t. Both profiles are such lines.
double minimise_along(const Scaled& d, const std::vector<double>& k, const std::vector<double>& e,
                      double t_start, double floor, const BoundaryOptions& o) {
    auto f = [&](double t, double& g, double& h) {
        double v = 0;
        g = 0;
        h = 0;
        for (std::size_t i = 0; i < d.z.size(); ++i) {
            const double eta = k[i] * t + e[i], p = logistic(eta);
            v += softplus(eta) - d.not_low[i] * eta;
            g += (p - d.not_low[i]) * k[i];
            h += p * (1.0 - p) * k[i] * k[i];
        }
        return v;
    };
    return minimise_convex(f, std::max(floor, t_start), floor, o.max_iterations, o.tolerance);
}

// Profile of -ln L with c held: eta = b (z - c), min over b >= 0 (the model's w > 0).
double profile_at_midpoint(const Scaled& d, double c, double b_start, const BoundaryOptions& o) {
    std::vector<double> k(d.z.size()), e(d.z.size(), 0.0);
    for (std::size_t i = 0; i < k.size(); ++i)
        k[i] = d.z[i] - c;
    return minimise_along(d, k, e, b_start, 0.0, o);
}

// Profile of -ln L with b held: eta = a + b z, min over the intercept a = -b c.
double profile_at_slope(const Scaled& d, double b, double a_start, const BoundaryOptions& o) {
    std::vector<double> k(d.z.size(), 1.0), e(d.z.size());
    for (std::size_t i = 0; i < e.size(); ++i)
        e[i] = b * d.z[i];
    return minimise_along(d, k, e, a_start, -std::numeric_limits<double>::infinity(), o);
}

// One limit of a profile interval: from the estimate `at` outwards (direction +-1) in steps
// that double from first_step, until excess(v) > 0 or the bound; then Brent on the crossing.
// Returns false (open) when the bound is reached inside the interval.
template <class Excess>
bool profile_limit(Excess excess, double at, double first_step, double bound, int direction,
                   double& limit) {
    if (direction * (bound - at) <= 0)
        return false; // the estimate lies at or past the bound
    double inside = at, step = first_step;
    for (;;) {
        double trial = at + direction * step;
        const bool last = direction * (trial - bound) >= 0;
        if (last)
            trial = bound;
        if (excess(trial) > 0)
            return detail::brent_root(excess, inside, trial, 1e-10, 0.0, limit);
        if (last)
            return false;
        inside = trial;
        step *= 2.0;
    }
}

std::string format(double v) {
    std::ostringstream s;
    s.precision(6);
    s << v;
    return s.str();
}

} // namespace

double logistic_boundary_log_likelihood(std::span<const double> x,
                                        std::span<const std::uint8_t> outcome, double x50,
                                        double width) {
    double ll = 0;
    for (std::size_t i = 0; i < x.size() && i < outcome.size(); ++i) {
        const double eta = (x[i] - x50) / width;
        ll -= softplus(eta) - (outcome[i] ? 0.0 : eta);
    }
    return ll;
}

BoundaryFit fit_logistic_boundary(std::span<const double> x, std::span<const std::uint8_t> outcome,
                                  const BoundaryOptions& options) {
    detail::init_gsl();
    BoundaryFit r;
    r.n = static_cast<long>(x.size());
    if (x.size() != outcome.size()) {
        r.message = "x and outcome differ in length (" + std::to_string(x.size()) + " and " +
                    std::to_string(outcome.size()) + ")";
        return r;
    }
    if (x.size() < 2) {
        r.message = "fewer than 2 runs";
        return r;
    }
    if (!(options.confidence > 0 && options.confidence < 1) || !(options.search_ranges > 0)) {
        r.message = "confidence must be in (0, 1) and search_ranges > 0";
        return r;
    }
    double lo_max = -std::numeric_limits<double>::infinity(); // largest x with outcome 1
    double hi_min = std::numeric_limits<double>::infinity();  // smallest x with outcome 0
    double lo_min = hi_min, hi_max = lo_max;
    for (std::size_t i = 0; i < x.size(); ++i) {
        if (!std::isfinite(x[i])) {
            r.message = "x[" + std::to_string(i) + "] is not finite";
            return r;
        }
        if (outcome[i] > 1) {
            r.message = "outcome[" + std::to_string(i) + "] is not 0 or 1";
            return r;
        }
        if (outcome[i]) {
            ++r.n_low_side;
            lo_max = std::max(lo_max, x[i]);
            lo_min = std::min(lo_min, x[i]);
        } else {
            hi_min = std::min(hi_min, x[i]);
            hi_max = std::max(hi_max, x[i]);
        }
    }
    r.status = FitStatus::degenerate;
    if (r.n_low_side == 0 || r.n_low_side == r.n) {
        r.message = "every run has outcome " + std::to_string(r.n_low_side ? 1 : 0) +
                    ": no boundary to fit";
        return r;
    }
    if (lo_max <= hi_min) {
        r.message = "the outcomes are separated by x (outcome 1 up to " + format(lo_max) +
                    ", outcome 0 from " + format(hi_min) +
                    "): a step, the likelihood grows without bound as w -> 0";
        return r;
    }
    if (lo_min >= hi_max) {
        r.message = "the outcome rises with x (every outcome 1 at or above every outcome 0)";
        return r;
    }

    Scaled d;
    const auto [mn, mx] = std::minmax_element(x.begin(), x.end());
    d.x_min = *mn;
    d.range = *mx - *mn; // > 0: the outcomes overlap in x, so x is not constant
    for (std::size_t i = 0; i < x.size(); ++i) {
        d.z.push_back((x[i] - d.x_min) / d.range);
        d.not_low.push_back(outcome[i] ? 0.0 : 1.0);
    }
    // Newton's method on (a, b), eta = a + b z: -ln L is convex there, and with overlapping
    // outcomes its minimum exists.
    double a = 0, b = 0, value = nll_linear(d, a, b);
    bool converged = false;
    for (r.iterations = 0; r.iterations < options.max_iterations; ++r.iterations) {
        double ga = 0, gb = 0, haa = 0, hab = 0, hbb = 0;
        for (std::size_t i = 0; i < d.z.size(); ++i) {
            const double z = d.z[i], p = logistic(a + b * z), w = p * (1.0 - p);
            ga += p - d.not_low[i];
            gb += (p - d.not_low[i]) * z;
            haa += w;
            hab += w * z;
            hbb += w * z * z;
        }
        const double det = haa * hbb - hab * hab;
        if (!(det > 0))
            break;
        double da = -(hbb * ga - hab * gb) / det, db = -(haa * gb - hab * ga) / det;
        double trial = nll_linear(d, a + da, b + db);
        for (int halvings = 0; halvings < 60 && !(trial <= value); ++halvings) {
            da *= 0.5;
            db *= 0.5;
            trial = nll_linear(d, a + da, b + db);
        }
        if (!(trial <= value))
            break;
        a += da;
        b += db;
        value = trial;
        if (std::abs(da) <= options.tolerance * (1 + std::abs(a)) &&
            std::abs(db) <= options.tolerance * (1 + std::abs(b))) {
            converged = true;
            break;
        }
    }
    if (!converged || !std::isfinite(value)) {
        r.status = FitStatus::not_converged;
        r.message =
            "Newton's method did not converge in " + std::to_string(r.iterations) + " iterations";
        return r;
    }
    if (!(b > 0)) {
        r.message = "the outcome does not fall with x (1/w = " + format(b / d.range) + ")";
        return r;
    }
    const double c_hat = -a / b;
    r.x50 = d.x_min + c_hat * d.range;
    r.width = d.range / b;
    r.log_likelihood = -value;

    // Profile intervals: 2 (profile - minimum) = chi^2_1(confidence).
    const double half_threshold = 0.5 * gsl_cdf_chisq_Pinv(options.confidence, 1.0);
    const double reach = options.search_ranges;
    auto excess_c = [&](double c) {
        return profile_at_midpoint(d, c, b, options) - value - half_threshold;
    };
    double v = 0;
    r.x50_low_open = !profile_limit(excess_c, c_hat, 0.01, -reach, -1, v);
    r.x50_low = r.x50_low_open ? 0.0 : d.x_min + v * d.range;
    r.x50_high_open = !profile_limit(excess_c, c_hat, 0.01, 1.0 + reach, +1, v);
    r.x50_high = r.x50_high_open ? 0.0 : d.x_min + v * d.range;
    // The width on ln b: w from 1e-4 ranges (b = 1e4) to `reach` ranges (b = 1 / reach).
    const double u_hat = std::log(b);
    auto excess_u = [&](double u) {
        const double slope = std::exp(u);
        return profile_at_slope(d, slope, a * slope / b, options) - value - half_threshold;
    };
    r.width_high_open = !profile_limit(excess_u, u_hat, 0.1, std::log(1.0 / reach), -1, v);
    r.width_high = r.width_high_open ? 0.0 : d.range / std::exp(v);
    r.width_low_open = !profile_limit(excess_u, u_hat, 0.1, std::log(1e4), +1, v);
    r.width_low = r.width_low_open ? 0.0 : d.range / std::exp(v);
    r.status = FitStatus::ok;
    if (r.x50_low_open || r.x50_high_open || r.width_high_open || r.width_low_open)
        r.message = "some limits are open within the search";
    return r;
}

} // namespace flowarrest::analysis
