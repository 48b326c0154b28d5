// The adaptive campaign's planner on synthetic arrest times with a known divergence: a
// log-normal t_c whose mean is t0 + A (mu_c - mu)^-alpha below mu_c, and no arrest above.
#include "analysis/campaign.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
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

struct Outcome {
    CampaignStep last;
    long runs = 0, rounds = 0;
    double run_time = 0; // summed simulated time, the cost
};

Outcome run_campaign(const SyntheticLaw& law, std::uint64_t world, const CampaignSettings& s) {
    std::map<std::pair<long long, std::uint64_t>, CampaignRun> runs;
    Outcome out;
    for (int round = 0; round < 500; ++round) {
        std::vector<CampaignRun> list;
        for (const auto& [key, r] : runs)
            list.push_back(r);
        out.last = plan_campaign_step(list, s);
        if (out.last.phase == CampaignPhase::done)
            break;
        EXPECT_FALSE(out.last.requests.empty()) << out.last.reason;
        EXPECT_FALSE(out.last.reason.empty());
        for (const RunRequest& q : out.last.requests) {
            const auto key = std::make_pair(std::llround(q.ratio * 1e9), q.seed);
            const double t_c = law.arrest_time(q.ratio, q.seed, world);
            CampaignRun r{q.ratio, q.seed, t_c <= q.t_max, std::min(t_c, q.t_max), q.t_max, q.ratio};
            if (q.extend) {
                EXPECT_TRUE(runs.count(key)) << "extension of a run that does not exist";
                out.run_time += r.t - runs[key].t;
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
    ASSERT_EQ(o.last.phase, CampaignPhase::done) << o.last.reason;
    // The bracket holds the truth: a arrests (below mu_c), b does not.
    EXPECT_LT(o.last.bracket_lo, law.mu_c);
    EXPECT_GE(o.last.bracket_hi + 1e-12, law.mu_c - s.bracket_width);
    ASSERT_GE(o.last.half_width, 0) << o.last.reason;
    EXPECT_LE(o.last.half_width, s.target_half_width) << o.last.reason;
    EXPECT_NEAR(o.last.fit.mu_c, law.mu_c, o.last.half_width) << o.last.reason;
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
    EXPECT_EQ(s.validate().size(), 2u);
}

// Coverage: the campaign's 95% interval of mu_c covers the truth in at least 90 of 100
// seeded repetitions (issue 14). FLOWARREST_CAMPAIGN_REPEATS sets a smaller count for CI.
TEST(Campaign, IntervalCoversTheTruthAtItsNominalLevel) {
    const char* env = std::getenv("FLOWARREST_CAMPAIGN_REPEATS");
    const int repeats = env ? std::atoi(env) : 100;
    const SyntheticLaw law;
    CampaignSettings s;
    int covered = 0, fitted = 0;
    long runs = 0;
    for (int w = 0; w < repeats; ++w) {
        const Outcome o = run_campaign(law, 1000 + static_cast<std::uint64_t>(w), s);
        runs += o.runs;
        if (o.last.half_width < 0)
            continue;
        ++fitted;
        covered += std::fabs(o.last.fit.mu_c - law.mu_c) <= o.last.half_width;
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
    CampaignSettings s;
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
