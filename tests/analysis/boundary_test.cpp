#include "support/tsv.hpp"

#include "analysis/boundary.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

using namespace flowarrest::analysis;
using flowarrest::testing::data_path;
using flowarrest::testing::read_tsv;

namespace {
// Against scipy (Nelder-Mead then BFGS at gtol 1e-11; limits by brentq at xtol 1e-13 on
// profiles minimised to 1e-12): both optima are far tighter than this.
constexpr double kReferenceTol = 1e-6;

struct Data {
    std::vector<double> x;
    std::vector<std::uint8_t> y;
};

// n runs at each x, outcome 1 with the model's probability.
Data draw(const std::vector<double>& xs, int n, double x50, double w, std::mt19937_64& rng) {
    Data d;
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (double x : xs)
        for (int k = 0; k < n; ++k) {
            d.x.push_back(x);
            d.y.push_back(u(rng) < 1.0 / (1.0 + std::exp((x - x50) / w)) ? 1 : 0);
        }
    return d;
}
} // namespace

TEST(Boundary, MatchesScipyReference) {
    const auto data = read_tsv(data_path("boundary_sample.tsv"));
    const auto ref = read_tsv(data_path("boundary_sample.ref.tsv"));
    std::vector<std::uint8_t> y;
    for (double v : data.column("y"))
        y.push_back(static_cast<std::uint8_t>(v));
    const BoundaryFit f = fit_logistic_boundary(data.column("x"), y);
    ASSERT_TRUE(f.ok()) << f.message;
    EXPECT_FALSE(f.x50_low_open || f.x50_high_open || f.width_low_open || f.width_high_open);
    EXPECT_NEAR(f.x50, ref.column("x50")[0], kReferenceTol * ref.column("x50")[0]);
    EXPECT_NEAR(f.width, ref.column("width")[0], kReferenceTol * ref.column("width")[0]);
    EXPECT_NEAR(f.log_likelihood, ref.column("log_likelihood")[0], kReferenceTol);
    for (const char* c : {"x50_low", "x50_high", "width_low", "width_high"}) {
        const double expect = ref.column(c)[0];
        const double got = std::string(c) == "x50_low"     ? f.x50_low
                           : std::string(c) == "x50_high"  ? f.x50_high
                           : std::string(c) == "width_low" ? f.width_low
                                                           : f.width_high;
        EXPECT_NEAR(got, expect, kReferenceTol * expect) << c;
    }
    // The estimate maximises the likelihood: nudging either parameter lowers it.
    const double ll = logistic_boundary_log_likelihood(data.column("x"), y, f.x50, f.width);
    EXPECT_NEAR(ll, f.log_likelihood, 1e-12 * std::abs(ll));
    for (double dx : {-1e-4, 1e-4})
        EXPECT_LT(logistic_boundary_log_likelihood(data.column("x"), y, f.x50 + dx, f.width), ll);
    for (double fw : {0.99, 1.01})
        EXPECT_LT(logistic_boundary_log_likelihood(data.column("x"), y, f.x50, f.width * fw), ll);
}

// Shifting and scaling x moves the midpoint and the width with it (the likelihood depends on
// (x - x50) / w only): an invariant, to the solvers' tolerance.
TEST(Boundary, FollowsAnAffineChangeOfX) {
    std::mt19937_64 rng(5);
    const Data d = draw({0.1, 0.12, 0.14, 0.16, 0.18}, 6, 0.14, 0.015, rng);
    const BoundaryFit f = fit_logistic_boundary(d.x, d.y);
    ASSERT_TRUE(f.ok()) << f.message;
    std::vector<double> x2;
    for (double v : d.x)
        x2.push_back(3.0 * v + 7.0);
    const BoundaryFit g = fit_logistic_boundary(x2, d.y);
    ASSERT_TRUE(g.ok()) << g.message;
    EXPECT_NEAR(g.x50, 3.0 * f.x50 + 7.0, 1e-9);
    EXPECT_NEAR(g.width, 3.0 * f.width, 1e-9);
    ASSERT_FALSE(f.x50_low_open || g.x50_low_open || f.width_high_open || g.width_high_open);
    EXPECT_NEAR(g.x50_low, 3.0 * f.x50_low + 7.0, 1e-8);
    EXPECT_NEAR(g.width_high, 3.0 * f.width_high, 1e-8);
}

// The profile interval of x50 covers the truth at about its nominal level: 400 data sets of
// 6 ratios x 8 runs around a known boundary. At 95% the expected count is 380 (binomial sd
// 4.4); the likelihood ratio interval is asymptotic, so small samples may undercover a
// little. The test asks >= 364 (91%), 3.6 sd below nominal; a wrong threshold (a 68% interval)
// would give ~270.
TEST(Boundary, IntervalCoversTheTruthAtItsNominalLevel) {
    std::mt19937_64 rng(11);
    const std::vector<double> xs{0.30, 0.32, 0.34, 0.36, 0.38, 0.40};
    int covered = 0, fitted = 0;
    for (int rep = 0; rep < 400; ++rep) {
        const Data d = draw(xs, 8, 0.355, 0.015, rng);
        const BoundaryFit f = fit_logistic_boundary(d.x, d.y);
        if (!f.ok())
            continue; // separated samples (a step) have no estimate
        ++fitted;
        const double lo = f.x50_low_open ? -1e9 : f.x50_low;
        const double hi = f.x50_high_open ? 1e9 : f.x50_high;
        covered += lo <= 0.355 && 0.355 <= hi;
    }
    EXPECT_GE(fitted, 390);
    EXPECT_GE(covered, 364) << "of " << fitted;
    std::printf("[ boundary ] x50 interval covers the truth in %d of %d fitted samples\n", covered,
                fitted);
}

TEST(Boundary, DegenerateSamplesSayWhy) {
    const std::vector<double> x{0.1, 0.2, 0.3, 0.4};
    { // a step: 1, 1 below, 0, 0 above
        const BoundaryFit f = fit_logistic_boundary(x, std::vector<std::uint8_t>{1, 1, 0, 0});
        EXPECT_EQ(f.status, FitStatus::degenerate);
        EXPECT_NE(f.message.find("separated"), std::string::npos) << f.message;
        EXPECT_NE(f.message.find("up to 0.2, outcome 0 from 0.3"), std::string::npos) << f.message;
    }
    { // a step with a tie at the edge (quasi-separation): still no estimate
        const std::vector<double> xt{0.1, 0.2, 0.2, 0.3};
        const BoundaryFit f = fit_logistic_boundary(xt, std::vector<std::uint8_t>{1, 1, 0, 0});
        EXPECT_EQ(f.status, FitStatus::degenerate);
    }
    EXPECT_EQ(fit_logistic_boundary(x, std::vector<std::uint8_t>{1, 1, 1, 1}).status,
              FitStatus::degenerate);
    EXPECT_EQ(fit_logistic_boundary(x, std::vector<std::uint8_t>{0, 0, 1, 1}).status,
              FitStatus::degenerate);
    { // overlapping but rising on the whole: the estimate of 1/w is negative
        const std::vector<double> xr{0.1, 0.1, 0.1, 0.2, 0.2, 0.2, 0.3, 0.3, 0.3};
        const BoundaryFit f =
            fit_logistic_boundary(xr, std::vector<std::uint8_t>{0, 0, 1, 1, 0, 1, 1, 1, 0});
        EXPECT_EQ(f.status, FitStatus::degenerate);
        EXPECT_NE(f.message.find("does not fall"), std::string::npos) << f.message;
    }
    const double nan = std::nan("");
    EXPECT_EQ(fit_logistic_boundary(std::vector<double>{0.1, nan}, std::vector<std::uint8_t>{1, 0})
                  .status,
              FitStatus::invalid_input);
    EXPECT_EQ(fit_logistic_boundary(x, std::vector<std::uint8_t>{1, 0}).status,
              FitStatus::invalid_input);
    EXPECT_EQ(fit_logistic_boundary(x, std::vector<std::uint8_t>{1, 2, 0, 0}).status,
              FitStatus::invalid_input);
}

// Two runs on the wrong side (one at 0.24 above, one at 0.25 below): the estimate exists, the width
// is small but positive, and the midpoint's interval stays inside the data's span.
TEST(Boundary, ANearStepHasANarrowWidthAndAClosedMidpoint) {
    std::vector<double> x;
    std::vector<std::uint8_t> y;
    for (double v : {0.22, 0.23, 0.24, 0.25, 0.26})
        for (int k = 0; k < 8; ++k) {
            x.push_back(v);
            y.push_back(v < 0.245 ? 1 : 0);
        }
    y[8 * 2] = 0; // one run at 0.24 on the high side
    y[8 * 3] = 1; // one run at 0.25 on the low side
    const BoundaryFit f = fit_logistic_boundary(x, y);
    ASSERT_TRUE(f.ok()) << f.message;
    EXPECT_GT(f.x50, 0.24);
    EXPECT_LT(f.x50, 0.25);
    EXPECT_GT(f.width, 0.0);
    EXPECT_LT(f.width, 0.01);
    EXPECT_FALSE(f.x50_low_open);
    EXPECT_FALSE(f.x50_high_open);
    EXPECT_GE(f.x50_low, 0.22);
    EXPECT_LE(f.x50_high, 0.26);
}
