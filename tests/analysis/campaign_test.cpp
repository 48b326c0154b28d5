// The adaptive campaign's planner on synthetic arrest times with a known divergence: a
// log-normal t_c whose mean is t0 + A (mu_c - mu)^-alpha below mu_c, and no arrest above.
#include "analysis/campaign.hpp"

#include <gtest/gtest.h>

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
