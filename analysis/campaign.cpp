#include "analysis/campaign.hpp"

#include "analysis/gsl_support.hpp"
#include "analysis/lognormal.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

namespace flowarrest::analysis {

const char* to_string(CampaignPhase p) {
    switch (p) {
    case CampaignPhase::bracket:
        return "bracket";
    case CampaignPhase::design:
        return "design";
    case CampaignPhase::refine:
        return "refine";
    case CampaignPhase::done:
        return "done";
    }
    return "?";
}

std::vector<std::string> CampaignSettings::validate() const {
    std::vector<std::string> problems;
    auto check = [&](bool ok, const std::string& what) {
        if (!ok)
            problems.push_back(what);
    };
    check(ratio_lo > 0 && ratio_hi > ratio_lo && std::isfinite(ratio_hi),
          "the first bracket needs 0 < ratio_lo < ratio_hi");
    check(bracket_seeds >= 1 && design_seeds >= 2 && seeds_per_step >= 1,
          "seeds per ratio must be >= 1 (design >= 2)");
    check(bracket_width > 0, "bracket_width must be > 0");
    check(first_seed >= 1, "first_seed must be >= 1");
    check(bisect_width > 0, "bisect_width must be > 0");
    check(!design.empty() &&
              std::all_of(design.begin(), design.end(), [](double f) { return f > 0 && f <= 1; }),
          "design fractions must be in (0, 1]");
    check(target_half_width > 0, "target_half_width must be > 0");
    check(confidence > 0 && confidence < 1, "confidence must be in (0, 1)");
    check(max_runs >= 1, "max_runs must be >= 1");
    check(mean_min_arrested >= 1, "mean_min_arrested must be >= 1");
    check(extend_factor > 1, "extend_factor must be > 1");
    check(extend_probability > 0 && extend_probability <= 1,
          "extend_probability must be in (0, 1]");
    check(t_max > 0 && std::isfinite(t_max), "t_max must be > 0");
    check(max_t_max >= t_max && std::isfinite(max_t_max), "max_t_max must be >= t_max");
    check(!fixed_t0 || (std::isfinite(*fixed_t0) && *fixed_t0 >= 0), "fixed_t0 must be >= 0");
    check(std::isfinite(t0_min) && t0_min >= 0 && t0_max > t0_min,
          "t0's range needs 0 <= t0_min < t0_max");
    check(!fixed_t0 || (t0_min == 0 && t0_max == std::numeric_limits<double>::infinity()),
          "t0 is either held (fixed_t0) or fitted in a range (t0_min, t0_max), not both");
    return problems;
}

namespace {

struct Group {
    double ratio = 0;
    std::vector<const CampaignRun*> runs;
    long arrested = 0;
    std::uint64_t max_seed = 0;
    double fraction() const {
        return static_cast<double>(arrested) / static_cast<double>(runs.size());
    }
};

// Ratios closer than this (relative) are the same ratio.
bool same_ratio(double a, double b) {
    return std::fabs(a - b) <= 1e-9 * std::max(std::fabs(a), std::fabs(b));
}

std::vector<Group> group_by_ratio(std::span<const CampaignRun> runs) {
    std::vector<Group> groups;
    for (const CampaignRun& r : runs) {
        auto g = std::find_if(groups.begin(), groups.end(),
                              [&](const Group& x) { return same_ratio(x.ratio, r.ratio); });
        if (g == groups.end()) {
            groups.push_back(Group{r.ratio, {}, 0, 0});
            g = groups.end() - 1;
        }
        g->runs.push_back(&r);
        g->arrested += r.arrested ? 1 : 0;
        g->max_seed = std::max(g->max_seed, r.seed);
    }
    std::sort(groups.begin(), groups.end(),
              [](const Group& a, const Group& b) { return a.ratio < b.ratio; });
    return groups;
}

const Group* find_group(const std::vector<Group>& groups, double ratio) {
    for (const Group& g : groups)
        if (same_ratio(g.ratio, ratio))
            return &g;
    return nullptr;
}

// `count` new seeds at `ratio`, after the largest seed used there (from `first_seed` at a
// new ratio).
void request_new(std::vector<RunRequest>& out, const std::vector<Group>& groups, double ratio,
                 int count, double t_max, std::uint64_t first_seed) {
    const Group* g = find_group(groups, ratio);
    const std::uint64_t first = g ? std::max(g->max_seed + 1, first_seed) : first_seed;
    for (int k = 0; k < count; ++k)
        out.push_back(RunRequest{ratio, first + static_cast<std::uint64_t>(k), t_max, false});
}

struct FittedPoint {
    CampaignPoint point;
    LognormalFit law;
    const Group* group = nullptr;
};

std::vector<FittedPoint> fit_points(const std::vector<Group>& groups, double up_to,
                                    const CampaignSettings& s) {
    MeanIntervalOptions interval;
    interval.method = s.mean_interval;
    interval.min_arrested = s.mean_min_arrested;
    interval.confidence = s.confidence;
    std::vector<FittedPoint> out;
    for (const Group& g : groups) {
        if (g.ratio > up_to * (1 + 1e-12) || g.arrested == 0)
            continue;
        std::vector<double> t;
        std::vector<std::uint8_t> flag;
        double mu_sum = 0;
        for (const CampaignRun* r : g.runs) {
            t.push_back(r->t);
            flag.push_back(r->arrested ? 1 : 0);
            if (r->arrested)
                mu_sum += r->mu;
        }
        const LognormalFit law = fit_lognormal_censored(t, flag);
        const MeanInterval mean = lognormal_mean_interval(t, flag, law, interval);
        if (!law.ok() || !mean.ok)
            continue;
        FittedPoint p;
        p.point = {g.ratio,   mu_sum / static_cast<double>(g.arrested), mean.estimate, mean.low,
                   mean.high, static_cast<long>(g.runs.size()),         g.arrested};
        p.law = law;
        p.group = &g;
        out.push_back(p);
    }
    return out;
}

// Groups up to `up_to` with arrests whose mean has no interval under the settings (the
// profile likelihood open above, too few arrests, or no log-normal fit): the fit cannot use
// them, and only a longer horizon or more arrests can change that.
std::vector<const Group*> open_groups(const std::vector<Group>& groups, double up_to,
                                      const std::vector<FittedPoint>& fitted) {
    std::vector<const Group*> out;
    for (const Group& g : groups) {
        if (g.ratio > up_to * (1 + 1e-12) || g.arrested == 0)
            continue;
        const bool used = std::any_of(fitted.begin(), fitted.end(),
                                      [&](const FittedPoint& p) { return p.group == &g; });
        if (!used)
            out.push_back(&g);
    }
    return out;
}

struct FitInput {
    std::vector<double> mu, mean, lo, hi;
    DivergenceOptions options;
};
FitInput fit_input(const std::vector<CampaignPoint>& pts, const CampaignSettings& s) {
    FitInput in;
    for (const auto& p : pts) {
        in.mu.push_back(p.mu);
        in.mean.push_back(p.mean);
        in.lo.push_back(p.lo);
        in.hi.push_back(p.hi);
    }
    in.options.confidence = s.confidence;
    in.options.side_errors = s.side_errors;
    if (s.fixed_t0) {
        in.options.fix_t0 = true;
        in.options.t0_value = *s.fixed_t0;
    }
    in.options.t0_min = s.t0_min;
    in.options.t0_max = s.t0_max;
    return in;
}
DivergenceFit fit_of(const std::vector<CampaignPoint>& pts, const CampaignSettings& s) {
    const FitInput in = fit_input(pts, s);
    return fit_divergence(in.mu, in.mean, in.lo, in.hi, in.options);
}

// The two-sided normal quantile of a confidence level (1.96 at 0.95).
double two_sided_z(double confidence) { return detail::normal_quantile(0.5 * (1.0 + confidence)); }

// The fitted points, those whose mean falls past the peak left out (the model rises to mu_c).
std::vector<FittedPoint> screened_points(const std::vector<FittedPoint>& fitted) {
    std::vector<double> mu, mean;
    for (const auto& p : fitted) {
        mu.push_back(p.point.mu);
        mean.push_back(p.point.mean);
    }
    DivergenceScreenOptions options;
    options.min_arrested_fraction = 0;
    const DivergenceScreen screen = screen_past_divergence(mu, mean, {}, options);
    std::vector<FittedPoint> kept;
    for (std::size_t k : screen.kept)
        kept.push_back(fitted[k]);
    return kept;
}

MuCEstimate estimate_from(const std::vector<FittedPoint>& fitted, const CampaignSettings& s) {
    MuCEstimate e;
    for (const auto& p : fitted)
        e.points.push_back(p.point);
    if (e.points.size() >= 5) {
        e.fit = fit_of(e.points, s);
        if (e.fit.ok() && e.fit.std_errors_defined) {
            const double inflation = s.inflate_by_chi2 ? std::max(1.0, e.fit.reduced_chi2) : 1.0;
            const double z = two_sided_z(s.confidence);
            if (s.profile_interval) {
                const FitInput in = fit_input(e.points, s);
                const MuCProfile profile = profile_mu_c(in.mu, in.mean, in.lo, in.hi, e.fit,
                                                        z * z * inflation, in.options);
                if (profile.ok() && !profile.high_open) {
                    e.low = profile.low;
                    e.high = profile.high;
                    e.half_width = 0.5 * (profile.high - profile.low);
                }
            } else {
                e.half_width = z * e.fit.se_mu_c * std::sqrt(inflation);
                e.low = e.fit.mu_c - e.half_width;
                e.high = e.fit.mu_c + e.half_width;
            }
        }
    }
    return e;
}

// The design ratios below a bracket's lower end a: f a for each fraction f, or instead the
// ratio already run nearest to f a (at or below a, not taken by another fraction) when it
// lies within half the distance to the neighbouring fractions' ratios -- so that when a moves
// up (after extensions), the ratios run for the old a stay the design and only a fraction
// with no ratio near it gets a new one.
std::vector<double> design_ratios(const std::vector<Group>& groups, double a,
                                  std::vector<double> fractions) {
    std::sort(fractions.begin(), fractions.end(), std::greater<>());
    fractions.erase(std::unique(fractions.begin(), fractions.end()), fractions.end());
    std::vector<double> target;
    for (double f : fractions)
        target.push_back(f == 1.0 ? a : std::round(f * a * 1e4) / 1e4);
    std::vector<bool> taken(groups.size(), false);
    std::vector<double> out;
    for (std::size_t k = 0; k < target.size(); ++k) {
        double half_gap = INFINITY;
        if (k > 0)
            half_gap = std::min(half_gap, 0.5 * (target[k - 1] - target[k]));
        if (k + 1 < target.size())
            half_gap = std::min(half_gap, 0.5 * (target[k] - target[k + 1]));
        std::size_t best = groups.size();
        for (std::size_t g = 0; g < groups.size(); ++g) {
            const double d = std::fabs(groups[g].ratio - target[k]);
            if (taken[g] || groups[g].ratio > a * (1 + 1e-12) || (d >= half_gap && d > 0))
                continue;
            if (best == groups.size() || d < std::fabs(groups[best].ratio - target[k]))
                best = g;
        }
        if (best < groups.size()) {
            taken[best] = true;
            out.push_back(groups[best].ratio);
        } else {
            out.push_back(target[k]);
        }
    }
    return out;
}

// The chance that a run still flowing at t arrests by `until`, under a log-normal (m, s) of t_c.
double arrest_chance(double m, double s, double t, double until) {
    const double z0 = (std::log(t) - m) / s;
    const double z1 = (std::log(until) - m) / s;
    const double survive = 1 - detail::normal_cdf(z0);
    return survive > 0 ? (detail::normal_cdf(z1) - detail::normal_cdf(z0)) / survive : 0;
}

std::string fmt(double v) {
    std::ostringstream s;
    s.precision(4);
    s << v;
    return s.str();
}

} // namespace

MuCEstimate estimate_mu_c(std::span<const CampaignRun> runs, double up_to,
                          const CampaignSettings& settings) {
    const std::vector<Group> groups = group_by_ratio(runs);
    return estimate_from(screened_points(fit_points(groups, up_to, settings)), settings);
}

CampaignStep plan_campaign_step(std::span<const CampaignRun> runs, const CampaignSettings& s) {
    CampaignStep step;
    const std::vector<Group> groups = group_by_ratio(runs);
    const long started = static_cast<long>(runs.size());
    const bool budget_spent = started >= s.max_runs;
    // New runs reach as far as any run has (extensions lengthen the campaign's horizon).
    double horizon = s.t_max;
    for (const CampaignRun& r : runs)
        horizon = std::max(horizon, r.t_max);
    horizon = std::min(horizon, s.max_t_max);
    // `count` new runs at `ratio`, to the horizon.
    const auto request_at = [&](double ratio, int count) {
        request_new(step.requests, groups, ratio, count, horizon, s.first_seed);
    };

    // 1. Bracket.
    const Group* lo = find_group(groups, s.ratio_lo);
    const Group* hi = find_group(groups, s.ratio_hi);
    if (!budget_spent && (!lo || !hi)) {
        if (!lo)
            request_at(s.ratio_lo, s.bracket_seeds);
        if (!hi)
            request_at(s.ratio_hi, s.bracket_seeds);
        step.reason = "the first bracket: " + fmt(s.ratio_lo) + " and " + fmt(s.ratio_hi);
        return step;
    }
    if (groups.empty()) {
        step.phase = CampaignPhase::done;
        step.reason = "no runs and no budget";
        return step;
    }
    // a: the largest ratio where most runs arrested with every ratio above it (up to b) not;
    // b: the smallest ratio above a where most did not.
    double a = -1, b = -1;
    for (const Group& g : groups)
        if (g.fraction() >= 0.5)
            a = g.ratio;
    for (const Group& g : groups)
        if (g.ratio > a && g.fraction() < 0.5) {
            b = g.ratio;
            break;
        }
    step.bracket_lo = a;
    step.bracket_hi = b;
    if (!budget_spent) {
        if (a < 0) {
            request_at(groups.front().ratio / 2, s.bracket_seeds);
            step.reason =
                "no arrests at the lowest ratio " + fmt(groups.front().ratio) + ": halving it";
            return step;
        }
        if (b < 0) {
            request_at(groups.back().ratio * 1.5, s.bracket_seeds);
            step.reason = "most runs arrested at the highest ratio " + fmt(groups.back().ratio) +
                          ": raising it by half";
            return step;
        }
        if (b - a > s.bracket_width) {
            request_at(0.5 * (a + b), s.bracket_seeds);
            step.reason = "bisecting the bracket [" + fmt(a) + ", " + fmt(b) + "]";
            return step;
        }
    }
    if (a < 0 || b < 0) {
        step.phase = CampaignPhase::done;
        step.reason = "budget spent before mu_c was bracketed";
        return step;
    }

    // 2. Design: the fit ratios below a.
    step.phase = CampaignPhase::design;
    if (!budget_spent) {
        for (double ratio : design_ratios(groups, a, s.design)) {
            const Group* g = find_group(groups, ratio);
            const int have = g ? static_cast<int>(g->runs.size()) : 0;
            if (have < s.design_seeds)
                request_at(ratio, s.design_seeds - have);
        }
        if (!step.requests.empty()) {
            step.reason = "bracket [" + fmt(a) + ", " + fmt(b) + "]: the fit ratios below it";
            return step;
        }
    }

    // 3. Refine.
    step.phase = CampaignPhase::refine;
    // Every ratio up to a with an interval on its mean; the fit's points are those not past
    // the peak.
    const std::vector<FittedPoint> all_fitted = fit_points(groups, a, s);
    const std::vector<FittedPoint> fitted = screened_points(all_fitted);
    const MuCEstimate estimate = estimate_from(fitted, s);
    step.points = estimate.points;
    step.fit = estimate.fit;
    step.half_width = estimate.half_width;
    step.low = estimate.low;
    step.high = estimate.high;
    const double zq = two_sided_z(s.confidence);
    if (step.half_width >= 0 && step.half_width <= s.target_half_width) {
        step.phase = CampaignPhase::done;
        step.reason = "mu_c = " + fmt(step.fit.mu_c) + " [" + fmt(step.low) + ", " +
                      fmt(step.high) + "]: its half-width " + fmt(step.half_width) +
                      " is within the target " + fmt(s.target_half_width);
        return step;
    }
    if (budget_spent) {
        step.phase = CampaignPhase::done;
        step.reason = "budget of " + std::to_string(s.max_runs) + " runs spent" +
                      (step.half_width >= 0 ? ": mu_c = " + fmt(step.fit.mu_c) + " [" +
                                                  fmt(step.low) + ", " + fmt(step.high) + "]"
                                            : ": mu_c not determined");
        return step;
    }
    // Censored runs that will probably arrest soon are extended, not replaced.
    for (const auto& p : fitted)
        for (const CampaignRun* r : p.group->runs) {
            if (r->arrested)
                continue;
            const double until = std::min(s.extend_factor * r->t_max, s.max_t_max);
            if (until > r->t_max &&
                arrest_chance(p.law.m, p.law.s, r->t, until) >= s.extend_probability)
                step.requests.push_back(RunRequest{r->ratio, r->seed, until, true});
        }
    if (!step.requests.empty()) {
        step.reason =
            "extending " + std::to_string(step.requests.size()) +
            " censored runs likely to arrest (log-normal chance >= " + fmt(s.extend_probability) +
            ")";
        return step;
    }
    // A ratio below a whose mean the censored runs leave open above (its profile likelihood
    // has no upper limit) is left out of the fit, though near mu_c it is the point that
    // would place the divergence: its censored runs are extended, so that they arrest or
    // bound the mean. (Under Wald such a point entered with an interval it did not have.)
    for (const Group* g : open_groups(groups, a, all_fitted)) {
        for (const CampaignRun* r : g->runs) {
            const double until = std::min(s.extend_factor * r->t_max, s.max_t_max);
            if (!r->arrested && until > r->t_max)
                step.requests.push_back(RunRequest{r->ratio, r->seed, until, true});
        }
        if (!step.requests.empty()) {
            step.reason = "the mean at ratio " + fmt(g->ratio) + " (" +
                          std::to_string(g->arrested) + " of " + std::to_string(g->runs.size()) +
                          " arrested) has no upper limit: extending its " +
                          std::to_string(step.requests.size()) + " censored runs to " +
                          fmt(step.requests.front().t_max);
            return step;
        }
    }
    // The runs at b, all or mostly censored: where the divergence shows. Extended once (while
    // at the first t_max) when the fit cannot say where mu_c is, or when it puts b below mu_c
    // and its law (the power law's mean at b, the top point's spread and offset of measured mu
    // from ratio) gives them the chance. Once extended without arresting, b is not extended
    // again: (a, b) is bisected at the horizon reached, so the bracket narrows where the
    // extension said the boundary is.
    const Group* upper = find_group(groups, b);
    if (upper && !fitted.empty()) {
        const FittedPoint& top = fitted.back();
        const double mu_b = b + (top.point.mu - top.point.ratio);
        const bool fitted_mu_c = step.half_width >= 0;
        const bool below = fitted_mu_c && mu_b < step.fit.mu_c;
        double m_b = 0;
        if (below) {
            const double mean_b =
                step.fit.t0 + step.fit.A * std::pow(step.fit.mu_c - mu_b, -step.fit.alpha);
            m_b = std::log(mean_b) - 0.5 * top.law.s * top.law.s;
        }
        bool b_extended = false;
        for (const CampaignRun* r : upper->runs)
            b_extended = b_extended || r->t_max > s.t_max * (1 + 1e-12);
        if ((!fitted_mu_c || below) && !b_extended)
            for (const CampaignRun* r : upper->runs) {
                const double until = std::min(s.extend_factor * r->t_max, s.max_t_max);
                if (r->arrested || until <= r->t_max)
                    continue;
                if (!fitted_mu_c ||
                    arrest_chance(m_b, top.law.s, r->t, until) >= s.extend_probability)
                    step.requests.push_back(RunRequest{r->ratio, r->seed, until, true});
            }
        if (!step.requests.empty()) {
            step.reason =
                "extending the " + std::to_string(step.requests.size()) +
                " censored runs at b = " + fmt(b) + " to " + fmt(step.requests.front().t_max) +
                (fitted_mu_c ? ": the fit puts b below mu_c" : ": the fit does not determine mu_c");
            return step;
        }
        if ((!fitted_mu_c || below) && b_extended && b - a > s.bisect_width) {
            request_at(0.5 * (a + b), s.bracket_seeds);
            double b_reach = 0; // b's runs' own t_max, which the horizon may have passed
            for (const CampaignRun* r : upper->runs)
                b_reach = std::max(b_reach, r->t_max);
            step.reason = "b = " + fmt(b) + " did not arrest by " + fmt(b_reach) +
                          (fitted_mu_c ? " though the fit puts it below mu_c"
                                       : " and the fit does not determine mu_c") +
                          ": bisecting [" + fmt(a) + ", " + fmt(b) + "] at the horizon " +
                          fmt(horizon);
            return step;
        }
    }
    if (step.half_width < 0) {
        // No usable fit yet: more seeds nearest mu_c, where the divergence shows.
        const std::size_t n = step.points.size();
        for (std::size_t k = n >= 2 ? n - 2 : 0; k < n; ++k)
            request_at(step.points[k].ratio, s.seeds_per_step);
        if (step.requests.empty())
            request_at(a, s.seeds_per_step);
        step.reason = "the fit does not determine mu_c yet (" + std::to_string(n) +
                      " points): more seeds at the top ratios";
        return step;
    }
    // Where new seeds shrink the interval of mu_c most: each point's mean moved by one error
    // (on the log scale), refitted; the shift of mu_c squared is that point's share of the
    // variance, of which n / (n + added) remains after adding seeds.
    double best_gain = -1;
    std::size_t best = 0;
    for (std::size_t k = 0; k < step.points.size(); ++k) {
        std::vector<CampaignPoint> moved = step.points;
        const double sigma = (std::log(moved[k].hi) - std::log(moved[k].lo)) / (2 * zq);
        const double factor = std::exp(sigma);
        moved[k].mean *= factor;
        moved[k].lo *= factor;
        moved[k].hi *= factor;
        const DivergenceFit f = fit_of(moved, s);
        if (!f.ok())
            continue;
        const double shift = f.mu_c - step.fit.mu_c;
        const double n = static_cast<double>(step.points[k].runs);
        const double gain = shift * shift * s.seeds_per_step / (n + s.seeds_per_step);
        if (gain > best_gain) {
            best_gain = gain;
            best = k;
        }
    }
    request_at(step.points[best].ratio, s.seeds_per_step);
    step.reason = "mu_c = " + fmt(step.fit.mu_c) + " [" + fmt(step.low) + ", " + fmt(step.high) +
                  "]: " + std::to_string(s.seeds_per_step) + " seeds at ratio " +
                  fmt(step.points[best].ratio) + ", where they shrink the interval most";
    return step;
}

} // namespace flowarrest::analysis
