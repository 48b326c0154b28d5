#include "analysis/survival.hpp"

#include "analysis/gsl_support.hpp"
#include "analysis/lognormal.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace flowarrest::analysis {

SurvivalCurve kaplan_meier(std::span<const double> t, std::span<const std::uint8_t> arrested,
                           const SurvivalOptions& options) {
    detail::init_gsl();
    SurvivalCurve curve;
    curve.message = check_sample(t, arrested);
    if (!curve.message.empty())
        return curve;
    if (!(options.confidence > 0.0 && options.confidence < 1.0)) {
        curve.message = "confidence must be in (0, 1)";
        return curve;
    }
    const double z = detail::normal_quantile(0.5 + 0.5 * options.confidence);
    std::vector<std::size_t> order(t.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return t[a] < t[b]; });

    long at_risk = static_cast<long>(t.size());
    double s = 1.0, greenwood = 0.0;
    bool greenwood_finite = true;
    for (std::size_t k = 0; k < order.size();) {
        const double time = t[order[k]];
        long events = 0, leaving = 0;
        while (k < order.size() && t[order[k]] == time) {
            events += (arrested.empty() || arrested[order[k]]) ? 1 : 0;
            ++leaving;
            ++k;
        }
        if (events > 0) {
            s *= 1.0 - static_cast<double>(events) / static_cast<double>(at_risk);
            if (events < at_risk)
                greenwood += static_cast<double>(events) /
                             (static_cast<double>(at_risk) * static_cast<double>(at_risk - events));
            else
                greenwood_finite = false; // S = 0: the variance term is undefined, S is exact
            const double se = greenwood_finite ? s * std::sqrt(greenwood) : 0.0;
            double lo = s, hi = s;
            if (s > 0.0 && s < 1.0 && greenwood_finite) {
                if (options.transform == BandTransform::linear) {
                    lo = std::max(0.0, s - z * se);
                    hi = std::min(1.0, s + z * se);
                } else {
                    // Var(log(-log S)) = greenwood / log(S)^2.
                    const double w = z * std::sqrt(greenwood) / std::abs(std::log(s));
                    lo = std::pow(s, std::exp(w));
                    hi = std::pow(s, std::exp(-w));
                }
            }
            curve.t.push_back(time);
            curve.at_risk.push_back(at_risk);
            curve.arrested.push_back(events);
            curve.survival.push_back(s);
            curve.std_error.push_back(se);
            curve.lower.push_back(lo);
            curve.upper.push_back(hi);
        }
        at_risk -= leaving;
    }
    if (curve.t.empty()) {
        curve.status = FitStatus::degenerate;
        curve.message = "every run is censored: S(t) = 1 up to the largest t_max";
        return curve;
    }
    curve.status = FitStatus::ok;
    return curve;
}

} // namespace flowarrest::analysis
