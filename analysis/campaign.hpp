#pragma once
// campaign: where to run next so that mu_c is located with few runs (issue 14). A pure
// function of the runs so far at one friction; a driver runs what it proposes and calls it
// again (repro/campaign.sh). Three phases:
//  1. bracket: bisection on "did most runs arrest by t_max" between two ratios, a few seeds
//     per ratio, until the bracket [a, b] (a arrests, b does not) is narrower than a width;
//  2. design: the fit ratios below a (fractions of a, a itself included), a few seeds each;
//     when a later moves up, the ratios already run are kept and only a fraction with no
//     ratio near it gets a new one;
//  3. refine: fit t_mean - t0 = A (mu_c - mu)^-alpha to the censored log-normal means and add
//     seeds where they shrink the interval of mu_c most (each point's mean moved by its error,
//     refitted: the shift of mu_c squared, times the share of variance new seeds remove), or
//     extend censored runs the log-normal says will probably arrest soon -- those of the fitted
//     ratios, and those at b, once, when the fit is undetermined or predicts b below mu_c (the
//     divergence shows past a, where runs are censored); when that extension found no arrest,
//     bisect (a, b) at the horizon reached instead of extending again -- until the interval's
//     half-width is below the target or the budget is spent. New runs get the campaign's horizon: the
//     longest t_max any run has reached (at least t_max), so a re-bracketing after extensions
//     compares like with like.
#include "analysis/divergence_fit.hpp"
#include "analysis/lognormal.hpp"

#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace flowarrest::analysis {

struct CampaignRun {
    double ratio = 0;       // applied tau_a / p_a: what the campaign chooses
    std::uint64_t seed = 0; // the run's seed
    bool arrested = false;
    double t = 0;     // t_c, or the time reached when censored
    double t_max = 0; // the run's end time
    double mu = 0;    // measured stress ratio (the fit's abscissa: mean over a group's arrests)
};

struct CampaignSettings {
    double ratio_lo = 0.05, ratio_hi = 0.6; // the first bracket
    int bracket_seeds = 4;
    double bracket_width = 0.02;
    // After b's runs were extended and still did not arrest, (a, b) is bisected at the horizon
    // reached while it is wider than this (b is not extended a second time: on the real scene
    // at mu_s = 0.065 three extensions of b cost 30% of a campaign and found nothing,
    // docs/campaign.md).
    double bisect_width = 0.005;
    std::vector<double> design = {0.4, 0.65, 0.8, 0.9, 0.96, 1.0}; // fractions of a
    // 4, not 8: on the synthetic law of the tests the same coverage (188 of 200 against 189)
    // at 67 runs per campaign against 92 and a median cost of 0.15 of the grid's against 0.23
    // (docs/campaign.md, session 13); the refine phase adds seeds where they pay.
    int design_seeds = 4;
    int seeds_per_step = 4;
    // The seed of the first run at a new ratio (later ones continue after the largest used
    // there): campaigns with first seeds far apart are independent replicates of each other.
    std::uint64_t first_seed = 1;
    double target_half_width = 0.03;
    double confidence = 0.95;
    // The interval of mu_c: z se, with se inflated by sqrt(chi^2/dof) when that exceeds 1
    // (the PDG scale factor: the points scatter more than their intervals say). Measured on
    // the synthetic law of the tests: 86 of 100 intervals covered the truth without, 92 with.
    bool inflate_by_chi2 = true;
    // The interval's shape: the profile likelihood of mu_c (chi^2 + z^2, times the same
    // inflation; asymmetric near the divergence), or z se about the estimate.
    bool profile_interval = true;
    // The interval of each ratio's log-normal mean, the points the power law is fitted to
    // (the same choice as postprocess ensemble's --mean-interval).
    MeanIntervalMethod mean_interval = MeanIntervalMethod::profile;
    long mean_min_arrested = 1;
    // The power law's weights: each point's interval side facing the model, or half its
    // length (DivergenceOptions::side_errors; postprocess powerlaw --side-errors).
    bool side_errors = false;
    // t0 held in the power law (DivergenceOptions::fix_t0): the collapse time measured from
    // the runs' time series (repro/collapse_time.sh), so that the fit has three parameters;
    // unset: t0 fitted.
    std::optional<double> fixed_t0;
    // Or t0 fitted within [t0_min, t0_max] (DivergenceOptions::t0_min, t0_max): the measured
    // collapse's bracket, from its strain rate's peak to the end of its compaction.
    double t0_min = 0.0;
    double t0_max = std::numeric_limits<double>::infinity();
    long max_runs = 400;        // budget, in runs started (extensions not counted)
    double extend_factor = 3.0; // a censored run is extended to this multiple of its t_max...
    double extend_probability =
        0.5;                // ...when the log-normal gives it this chance to arrest by then
    double t_max = 2e4;     // of the first runs (later: the longest any run reached)
    double max_t_max = 2e5; // no run is extended past this
    std::vector<std::string> validate() const;
};

struct RunRequest {
    double ratio = 0;
    std::uint64_t seed = 0;
    double t_max = 0;
    bool extend = false; // continue the existing run (ratio, seed) to t_max
};

enum class CampaignPhase { bracket, design, refine, done };
const char* to_string(CampaignPhase p);

struct CampaignPoint {
    double ratio = 0, mu = 0, mean = 0, lo = 0, hi = 0; // censored log-normal mean, interval
    long runs = 0, arrested = 0;
};

struct CampaignStep {
    CampaignPhase phase = CampaignPhase::bracket;
    std::vector<RunRequest> requests; // empty when done
    double bracket_lo = 0, bracket_hi = 0;
    std::vector<CampaignPoint> points; // the fit's points (refine, done)
    DivergenceFit fit;                 // when fitted
    double half_width = -1;            // of mu_c at `confidence`; -1 when not fitted
    double low = 0, high = 0;          // the interval (half_width = (high - low) / 2)
    std::string reason;                // one sentence: what is proposed and why, or why done
};

// mu_c from runs at one friction, as the refine phase estimates it: the censored log-normal
// mean of every ratio <= up_to with an arrest, points past the peak left out, the power law
// fitted with the means' intervals as weights; the interval as set (profile or z se).
struct MuCEstimate {
    std::vector<CampaignPoint> points;
    DivergenceFit fit;
    double half_width = -1; // -1 when not fitted (fewer than 5 points, the fit failed, or
                            // the profile has no upper limit)
    double low = 0, high = 0;
};
MuCEstimate estimate_mu_c(std::span<const CampaignRun> runs, double up_to,
                          const CampaignSettings& settings);

// runs: every run so far at one friction (any order). Seeds of new runs continue after the
// largest seed used at that ratio.
CampaignStep plan_campaign_step(std::span<const CampaignRun> runs,
                                const CampaignSettings& settings);

} // namespace flowarrest::analysis
