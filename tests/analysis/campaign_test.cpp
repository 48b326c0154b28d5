// The adaptive campaign's planner on synthetic arrest times with a known divergence: a
// log-normal t_c whose mean is t0 + A (mu_c - mu)^-alpha below mu_c, and no arrest above.
#include "analysis/campaign.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <random>
#include <string>
#include <vector>

namespace {
using namespace flowarrest::analysis;

struct SyntheticLaw {
    double mu_c = 0.40, alpha = 1.0, t0 = 2000, A = 300, s = 0.3;
    // The run's arrest time (infinite above mu_c), a fixed function of (ratio, seed, world).
    double arrest_time(double ratio, std::uint64_t seed, std::uint64_t world) const {
        if (ratio >= mu_c)
            return INFINITY;
        std::seed_seq seq{static_cast<std::uint64_t>(std::llround(ratio * 1e9)), seed, world};
        std::mt19937_64 rng(seq);
        std::normal_distribution<double> normal(0.0, 1.0);
        const double mean = t0 + A * std::pow(mu_c - ratio, -alpha);
        return std::exp(std::log(mean) - 0.5 * s * s + s * normal(rng));
    }
};

// Settings a measurement may vary without a rebuild (docs/campaign.md):
// FLOWARREST_CAMPAIGN_DESIGN_SEEDS, FLOWARREST_CAMPAIGN_SEEDS_PER_STEP,
// FLOWARREST_CAMPAIGN_INTERVAL=wald for the z se interval of mu_c instead of the profile, and
// FLOWARREST_CAMPAIGN_MEAN_INTERVAL=wald|profile for the interval of each ratio's mean, and
// FLOWARREST_CAMPAIGN_SIDE_ERRORS=1 for the power law weighted by the side facing the model,
// FLOWARREST_CAMPAIGN_FIX_T0=T for the power law with t0 held at T (the law's t0 is 2000),
// FLOWARREST_CAMPAIGN_T0_RANGE=LO:HI for t0 fitted within [LO, HI].
CampaignSettings settings_from_env() {
    CampaignSettings s;
    if (const char* v = std::getenv("FLOWARREST_CAMPAIGN_DESIGN_SEEDS"))
        s.design_seeds = std::atoi(v);
    if (const char* v = std::getenv("FLOWARREST_CAMPAIGN_SEEDS_PER_STEP"))
        s.seeds_per_step = std::atoi(v);
    const char* interval = std::getenv("FLOWARREST_CAMPAIGN_INTERVAL");
    s.profile_interval = !(interval && std::string(interval) == "wald");
    if (const char* v = std::getenv("FLOWARREST_CAMPAIGN_SIDE_ERRORS"))
        s.side_errors = std::string(v) == "1";
    if (const char* v = std::getenv("FLOWARREST_CAMPAIGN_MEAN_INTERVAL"))
        s.mean_interval = std::string(v) == "wald" ? MeanIntervalMethod::wald
                                                   : MeanIntervalMethod::profile;
    if (const char* v = std::getenv("FLOWARREST_CAMPAIGN_FIX_T0"))
        s.fixed_t0 = std::atof(v);
    if (const char* v = std::getenv("FLOWARREST_CAMPAIGN_T0_RANGE")) {
        const std::string range(v);
        s.t0_min = std::atof(range.substr(0, range.find(':')).c_str());
        s.t0_max = std::atof(range.substr(range.find(':') + 1).c_str());
    }
    EXPECT_TRUE(s.validate().empty());
    return s;
}

struct Outcome {
    CampaignStep last;
    long runs = 0, rounds = 0;
    double run_time = 0; // summed simulated time, the cost
    int most_extensions = 0; // the most times one run was extended
};

Outcome run_campaign(const SyntheticLaw& law, std::uint64_t world, const CampaignSettings& s) {
    std::map<std::pair<long long, std::uint64_t>, CampaignRun> runs;
    std::map<std::pair<long long, std::uint64_t>, int> extensions;
    Outcome out;
    for (int round = 0; round < 500; ++round) {
        std::vector<CampaignRun> list;
        for (const auto& [key, r] : runs)
            list.push_back(r);
        out.last = plan_campaign_step(list, s);
        if (out.last.phase == CampaignPhase::done)
            break;
        EXPECT_FALSE(out.last.requests.empty()) << out.last.reason;
        if (std::getenv("FLOWARREST_CAMPAIGN_TRACE")) // each round's reason, for a reader
            std::printf("  %s\n", out.last.reason.c_str());
        EXPECT_FALSE(out.last.reason.empty());
        for (const RunRequest& q : out.last.requests) {
            const auto key = std::make_pair(std::llround(q.ratio * 1e9), q.seed);
            const double t_c = law.arrest_time(q.ratio, q.seed, world);
            CampaignRun r{q.ratio, q.seed, t_c <= q.t_max, std::min(t_c, q.t_max), q.t_max, q.ratio};
            if (q.extend) {
                EXPECT_TRUE(runs.count(key)) << "extension of a run that does not exist";
                out.run_time += r.t - runs[key].t;
                out.most_extensions = std::max(out.most_extensions, ++extensions[key]);
            } else {
                EXPECT_FALSE(runs.count(key)) << "a seed proposed twice at ratio " << q.ratio;
                out.run_time += r.t;
                ++out.runs;
            }
            runs[key] = r;
        }
        ++out.rounds;
    }
    return out;
}

TEST(Campaign, BracketsThenFitsAndStopsAtTheTarget) {
    const SyntheticLaw law;
    CampaignSettings s;
    ASSERT_TRUE(s.validate().empty());
    const Outcome o = run_campaign(law, 1, s);
    std::printf("world 1: %ld runs, %ld rounds: %s\n", o.runs, o.rounds, o.last.reason.c_str());
    ASSERT_EQ(o.last.phase, CampaignPhase::done) << o.last.reason;
    // The bracket holds the truth: a arrests (below mu_c), b does not.
    EXPECT_LT(o.last.bracket_lo, law.mu_c);
    EXPECT_GE(o.last.bracket_hi + 1e-12, law.mu_c - s.bracket_width);
    ASSERT_GE(o.last.half_width, 0) << o.last.reason;
    EXPECT_LE(o.last.half_width, s.target_half_width) << o.last.reason;
    EXPECT_LE(o.last.low, law.mu_c) << o.last.reason;
    EXPECT_GE(o.last.high, law.mu_c) << o.last.reason;
    EXPECT_LE(o.runs, s.max_runs);
}

TEST(Campaign, ABudgetStopsItWithTheEstimateSoFar) {
    CampaignSettings s;
    s.max_runs = 30;
    s.target_half_width = 1e-4; // out of reach, so the budget ends it
    const Outcome o = run_campaign(SyntheticLaw{}, 2, s);
    EXPECT_EQ(o.last.phase, CampaignPhase::done);
    EXPECT_NE(o.last.reason.find("budget"), std::string::npos) << o.last.reason;
    EXPECT_LE(o.runs, 30 + s.design_seeds * static_cast<long>(s.design.size()));
}

TEST(Campaign, InvalidSettingsAreNamed) {
    CampaignSettings s;
    s.ratio_hi = s.ratio_lo;
    s.confidence = 1.5;
    s.bisect_width = 0;
    s.first_seed = 0;
    s.fixed_t0 = -1.0;
    EXPECT_EQ(s.validate().size(), 5u);
    s.t0_min = 800.0; // a range ending below its start, and a range beside a held t0
    s.t0_max = 500.0;
    EXPECT_EQ(s.validate().size(), 7u);
}

// Runs at one ratio: `count` seeds from `first`, arrested at t (slightly spread) or censored
// at t_max.
void add_runs(std::vector<CampaignRun>& runs, double ratio, int count, bool arrested, double t,
              double t_max, std::uint64_t first = 1) {
    for (int k = 0; k < count; ++k) {
        const double tk = arrested ? t * (1 + 0.01 * k) : t_max;
        runs.push_back({ratio, first + static_cast<std::uint64_t>(k), arrested, tk, t_max, ratio});
    }
}

// A replicate campaign (first_seed 101) starts its ratios at seed 101 and, at a ratio the
// records already hold with lower seeds, continues after them: no (ratio, seed) twice, no
// seed below 101 new.
TEST(Campaign, AFirstSeedMakesAnIndependentReplicate) {
    CampaignSettings s;
    s.first_seed = 101;
    const CampaignStep first = plan_campaign_step(std::vector<CampaignRun>{}, s);
    ASSERT_EQ(first.requests.size(), 2u * static_cast<std::size_t>(s.bracket_seeds));
    for (const RunRequest& r : first.requests)
        EXPECT_GE(r.seed, 101u);
    EXPECT_EQ(first.requests.front().seed, 101u);
    std::vector<CampaignRun> runs;
    add_runs(runs, s.ratio_lo, s.bracket_seeds, true, 5000, 2e4, 101);
    add_runs(runs, s.ratio_hi, s.bracket_seeds, false, 0, 2e4, 101);
    add_runs(runs, 0.5 * (s.ratio_lo + s.ratio_hi), 2, true, 5000, 2e4, 1); // another campaign's
    const CampaignStep next = plan_campaign_step(runs, s);
    ASSERT_FALSE(next.requests.empty());
    for (const RunRequest& r : next.requests)
        EXPECT_GE(r.seed, 101u) << "ratio " << r.ratio;
}

// A finished bracket [0.35, 0.369] and design (fractions 0.8, 0.9, 1 of a), with flat arrest
// times below a: the power law has nothing to fit.
std::vector<CampaignRun> flat_campaign(double t_max_b) {
    std::vector<CampaignRun> runs;
    add_runs(runs, 0.05, 4, true, 5000, 2e4);
    add_runs(runs, 0.6, 4, false, 0, 2e4);
    add_runs(runs, 0.325, 4, true, 5000, 2e4);
    add_runs(runs, 0.4625, 4, false, 0, 2e4);
    add_runs(runs, 0.39, 4, false, 0, 2e4);
    add_runs(runs, 0.35, 4, true, 5000, 2e4);
    add_runs(runs, 0.369, 4, false, 0, t_max_b);
    add_runs(runs, 0.28, 4, true, 5000, 2e4);
    add_runs(runs, 0.315, 4, true, 5000, 2e4);
    return runs;
}
CampaignSettings flat_settings() {
    CampaignSettings s;
    s.design = {0.8, 0.9, 1.0};
    s.design_seeds = 4;
    s.max_t_max = 1e5;
    return s;
}

TEST(Campaign, AnUndeterminedFitExtendsTheCensoredRunsAboveTheBracket) {
    // The divergence shows past a, where the runs are censored: they are extended (3 x t_max),
    // not replaced by new seeds at ratios that already arrest.
    const CampaignStep step = plan_campaign_step(flat_campaign(2e4), flat_settings());
    EXPECT_EQ(step.phase, CampaignPhase::refine) << step.reason;
    EXPECT_EQ(step.bracket_lo, 0.35);
    EXPECT_EQ(step.bracket_hi, 0.369);
    EXPECT_LT(step.half_width, 0) << step.reason;
    ASSERT_EQ(step.requests.size(), 4u) << step.reason;
    for (const RunRequest& q : step.requests) {
        EXPECT_TRUE(q.extend);
        EXPECT_EQ(q.ratio, 0.369);
        EXPECT_EQ(q.t_max, 6e4);
    }
}

TEST(Campaign, ExtensionsStopAtTheirLimit) {
    // Censored at 2e4 with the limit at 3e4: extended to 3e4, not 6e4.
    CampaignSettings s = flat_settings();
    s.max_t_max = 3e4;
    const CampaignStep step = plan_campaign_step(flat_campaign(2e4), s);
    ASSERT_EQ(step.requests.size(), 4u) << step.reason;
    for (const RunRequest& q : step.requests) {
        EXPECT_TRUE(q.extend);
        EXPECT_EQ(q.t_max, 3e4);
    }
}

TEST(Campaign, AnExtendedBThatDidNotArrestIsBisectedNotExtendedAgain) {
    // b = 0.369 was extended to 6e4 and none arrested: instead of a second extension (on the
    // real scene three of them cost 30% of a campaign, docs/campaign.md), bracket_seeds new
    // runs at the midpoint of (a, b), at the horizon the extension reached.
    const CampaignSettings s = flat_settings();
    const CampaignStep step = plan_campaign_step(flat_campaign(6e4), s);
    EXPECT_EQ(step.phase, CampaignPhase::refine) << step.reason;
    ASSERT_EQ(step.requests.size(), static_cast<std::size_t>(s.bracket_seeds)) << step.reason;
    for (const RunRequest& q : step.requests) {
        EXPECT_FALSE(q.extend) << step.reason;
        EXPECT_DOUBLE_EQ(q.ratio, 0.5 * (0.35 + 0.369));
        EXPECT_EQ(q.t_max, 6e4) << step.reason;
    }
    EXPECT_NE(step.reason.find("bisecting"), std::string::npos) << step.reason;
}

// A sharp transition like the real scene's at mu_s = 0.065 (docs/campaign.md: 8 of 8 arrest
// at 0.24 by 2e4, none at 0.25): arrest times short up to just below mu_c. Over 20 worlds no
// run is extended more than twice (once at b, once more if it then became a fit ratio's
// censored run) and the campaign ends with an interval.
TEST(Campaign, OnASharpTransitionNoRunIsExtendedAgainAndAgain) {
    SyntheticLaw law;
    law.mu_c = 0.25;
    law.A = 20;
    const CampaignSettings s = settings_from_env();
    int most = 0, fitted = 0, covered = 0;
    double time = 0, runs = 0;
    for (std::uint64_t w = 0; w < 20; ++w) {
        const Outcome o = run_campaign(law, 3000 + w, s);
        most = std::max(most, o.most_extensions);
        fitted += o.last.half_width >= 0;
        covered += o.last.half_width >= 0 && o.last.low <= law.mu_c && law.mu_c <= o.last.high;
        time += o.run_time;
        runs += static_cast<double>(o.runs);
    }
    std::printf("sharp law: at most %d extensions of a run, %d of 20 fitted, %d covered, "
                "%.1f runs and cost %.3g per campaign\n",
                most, fitted, covered, runs / 20, time / 20);
    EXPECT_LE(most, 2);
    EXPECT_GE(fitted, 18);
}

TEST(Campaign, ABracketNarrowerThanTheBisectionWidthAddsSeedsAtTheHorizon) {
    // The same, with the bracket already narrower than bisect_width: new seeds at the top fit
    // ratios, with the campaign's horizon (the longest t_max reached) as their t_max.
    CampaignSettings s = flat_settings();
    s.bisect_width = 0.02;
    const CampaignStep step = plan_campaign_step(flat_campaign(6e4), s);
    ASSERT_FALSE(step.requests.empty()) << step.reason;
    for (const RunRequest& q : step.requests) {
        EXPECT_FALSE(q.extend) << step.reason;
        EXPECT_LE(q.ratio, 0.35) << step.reason;
        EXPECT_EQ(q.t_max, 6e4) << step.reason;
    }
}

TEST(Campaign, ABracketThatMovesUpKeepsItsDesignRatios) {
    // The design for a = 0.30 was run; then the runs at 0.33 arrested after an extension, so
    // a = 0.33. Its fractions 0.4..0.9 have design ratios near them already (0.12..0.30):
    // only 0.96 a, with none near it, gets a new ratio, and a itself its missing seeds.
    std::vector<CampaignRun> runs;
    add_runs(runs, 0.05, 4, true, 2500, 2e4);
    add_runs(runs, 0.6, 4, false, 0, 2e4);
    for (double r : {0.12, 0.195, 0.24, 0.27, 0.288, 0.30})
        add_runs(runs, r, 8, true, 2000 + 300 / (0.4 - r), 2e4);
    add_runs(runs, 0.33, 4, true, 3e4, 6e4);
    add_runs(runs, 0.35, 4, false, 0, 2e4);
    CampaignSettings s;
    s.design_seeds = 8;
    const CampaignStep step = plan_campaign_step(runs, s);
    EXPECT_EQ(step.phase, CampaignPhase::design) << step.reason;
    EXPECT_EQ(step.bracket_lo, 0.33);
    std::map<double, int> asked;
    for (const RunRequest& q : step.requests) {
        EXPECT_FALSE(q.extend);
        EXPECT_EQ(q.t_max, 6e4); // the horizon
        ++asked[q.ratio];
    }
    ASSERT_EQ(asked.size(), 2u) << step.reason;
    EXPECT_EQ(asked[0.33], 4);                                // a: 4 -> design_seeds 8
    EXPECT_EQ(asked[std::round(0.96 * 0.33 * 1e4) / 1e4], 8); // 0.3168: nothing within 0.0066
}

// Coverage: the campaign's 95% interval of mu_c covers the truth in at least 90 of 100
// seeded repetitions (issue 14). FLOWARREST_CAMPAIGN_REPEATS sets another count,
// FLOWARREST_CAMPAIGN_INTERVAL=wald the z se interval instead of the profile (docs/campaign.md).
TEST(Campaign, IntervalCoversTheTruthAtItsNominalLevel) {
    const char* env = std::getenv("FLOWARREST_CAMPAIGN_REPEATS");
    const int repeats = env ? std::atoi(env) : 100;
    const SyntheticLaw law;
    const CampaignSettings s = settings_from_env();
    int covered = 0, fitted = 0;
    long runs = 0;
    for (int w = 0; w < repeats; ++w) {
        const Outcome o = run_campaign(law, 1000 + static_cast<std::uint64_t>(w), s);
        runs += o.runs;
        if (o.last.half_width < 0)
            continue;
        ++fitted;
        covered += o.last.low <= law.mu_c && law.mu_c <= o.last.high;
    }
    std::printf("campaign coverage: %d of %d covered (%d fitted), %.1f runs per campaign\n",
                covered, repeats, fitted, static_cast<double>(runs) / repeats);
    EXPECT_GE(covered, static_cast<int>(std::ceil(0.9 * repeats)));
}

} // namespace

namespace {
// The grid protocol of repro/ (SCALE=laptop at mu_s = 1: eleven ratios 0.10-0.40, 12 seeds
// and 24 at the five top ones) on the same synthetic law, with its seeds doubled until the same
// estimate reaches the target half-width; cost = summed simulated time. Against the campaign,
// median over 10 worlds (the goal is a fifth of the grid's cost on the real scene).
TEST(Campaign, CostsLessThanTheGridOnTheSyntheticLaw) {
    const SyntheticLaw law;
    const CampaignSettings s = settings_from_env(); // the grid's estimate uses its interval
    const std::vector<double> grid = {0.10, 0.15, 0.20, 0.25, 0.28, 0.30,
                                      0.32, 0.34, 0.36, 0.38, 0.40};
    std::vector<double> ratios;
    for (std::uint64_t w = 0; w < 10; ++w) {
        const Outcome c = run_campaign(law, 2000 + w, s);
        ASSERT_GE(c.last.half_width, 0);
        double grid_cost = 0, half = -1;
        for (int factor = 1; factor <= 64 && !(half >= 0 && half <= s.target_half_width);
             factor *= 2) {
            std::vector<CampaignRun> runs;
            grid_cost = 0;
            for (double r : grid) {
                const int seeds = (r >= 0.30 ? 24 : 12) * factor;
                for (int k = 1; k <= seeds; ++k) {
                    const double t_c = law.arrest_time(r, static_cast<std::uint64_t>(k), 2000 + w);
                    const double t = std::min(t_c, s.t_max);
                    runs.push_back({r, static_cast<std::uint64_t>(k), t_c <= s.t_max, t, s.t_max, r});
                    grid_cost += t;
                }
            }
            half = estimate_mu_c(runs, 1.0, s).half_width;
        }
        ratios.push_back(c.run_time / grid_cost);
        std::printf("world %llu: campaign %ld runs, cost %.3g, mu_c %.4f +- %.4f; grid cost %.3g "
                    "(half-width %.4f): ratio %.2f\n",
                    static_cast<unsigned long long>(w), c.runs, c.run_time, c.last.fit.mu_c,
                    c.last.half_width, grid_cost, half, c.run_time / grid_cost);
    }
    std::sort(ratios.begin(), ratios.end());
    const double median = 0.5 * (ratios[4] + ratios[5]);
    std::printf("median cost ratio campaign / grid: %.2f\n", median);
    EXPECT_LT(median, 1.0);
}
} // namespace
