#include "analysis/survival.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace flowarrest::analysis;

namespace {
constexpr double kExact = 1e-15; // products of a few exact fractions
}

TEST(KaplanMeier, HandComputedCaseWithCensoringAndTies) {
    // t: 1, 2, 2, 3+, 4, 5+   (+ = censored)
    // t=1: n=6, d=1 -> S = 5/6;  t=2: n=5, d=2 -> S = 5/6 * 3/5 = 1/2;
    // t=3 censored (n drops to 2 after it);  t=4: n=2, d=1 -> S = 1/4.
    const std::vector<double> t{2, 1, 4, 2, 5, 3};
    const std::vector<std::uint8_t> a{1, 1, 1, 1, 0, 0};
    const auto c = kaplan_meier(t, a, {0.95, BandTransform::linear});
    ASSERT_TRUE(c.ok());
    ASSERT_EQ(c.t.size(), 3u);
    EXPECT_EQ(c.t[0], 1.0);
    EXPECT_EQ(c.t[1], 2.0);
    EXPECT_EQ(c.t[2], 4.0);
    EXPECT_EQ(c.at_risk[0], 6);
    EXPECT_EQ(c.at_risk[1], 5);
    EXPECT_EQ(c.at_risk[2], 2);
    EXPECT_EQ(c.arrested[1], 2);
    EXPECT_NEAR(c.survival[0], 5.0 / 6.0, kExact);
    EXPECT_NEAR(c.survival[1], 0.5, kExact);
    EXPECT_NEAR(c.survival[2], 0.25, kExact);
    // Greenwood at t=2: S^2 (1/(6*5) + 2/(5*3)).
    const double var = 0.25 * (1.0 / 30.0 + 2.0 / 15.0);
    EXPECT_NEAR(c.std_error[1], std::sqrt(var), 1e-15);
    EXPECT_NEAR(c.lower[1], 0.5 - 1.959963984540054 * std::sqrt(var), 1e-12);
}

TEST(KaplanMeier, CensoredAtAnEventTimeCountsAsAtRisk) {
    const std::vector<double> t{1, 1, 2};
    const std::vector<std::uint8_t> a{1, 0, 1};
    const auto c = kaplan_meier(t, a);
    ASSERT_TRUE(c.ok());
    EXPECT_EQ(c.at_risk[0], 3);
    EXPECT_NEAR(c.survival[0], 2.0 / 3.0, kExact);
    EXPECT_EQ(c.at_risk[1], 1);
    EXPECT_EQ(c.survival[1], 0.0);
}

TEST(KaplanMeier, WithoutCensoringItIsTheEmpiricalSurvival) {
    const std::vector<double> t{5, 3, 1, 4, 2};
    const auto c = kaplan_meier(t);
    ASSERT_TRUE(c.ok());
    for (std::size_t k = 0; k < 5; ++k)
        EXPECT_NEAR(c.survival[k], 1.0 - static_cast<double>(k + 1) / 5.0, kExact);
}

TEST(KaplanMeier, LogLogBandStaysInsideZeroOneAndContainsS) {
    std::vector<double> t;
    std::vector<std::uint8_t> a;
    for (int k = 1; k <= 40; ++k) {
        t.push_back(k);
        a.push_back(k % 3 != 0);
    }
    const auto c = kaplan_meier(t, a);
    ASSERT_TRUE(c.ok());
    for (std::size_t k = 0; k < c.t.size(); ++k) {
        EXPECT_GE(c.lower[k], 0.0);
        EXPECT_LE(c.upper[k], 1.0);
        EXPECT_LE(c.lower[k], c.survival[k]);
        EXPECT_GE(c.upper[k], c.survival[k]);
        EXPECT_TRUE(std::isfinite(c.std_error[k]));
    }
}

TEST(KaplanMeier, AllCensoredAndBadInputAreReported) {
    const std::vector<double> t{1, 2};
    const std::vector<std::uint8_t> none{0, 0};
    EXPECT_EQ(kaplan_meier(t, none).status, FitStatus::degenerate);
    const std::vector<double> bad{1, -1};
    EXPECT_EQ(kaplan_meier(bad).status, FitStatus::invalid_input);
}
