#include "support/tsv.hpp"

#include "analysis/divergence_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace flowarrest::analysis;
using flowarrest::testing::data_path;
using flowarrest::testing::read_tsv;

namespace {
double rel(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

struct Points {
    std::vector<double> mu, tbar;
};
Points exact_points(const std::vector<double>& mu, double mu_c, double alpha, double t0, double A) {
    Points p{mu, {}};
    for (double m : mu)
        p.tbar.push_back(divergence_model(m, mu_c, alpha, t0, A));
    return p;
}
} // namespace

TEST(DivergenceFit, MatchesScipyLeastSquaresOnTheSameData) {
    const auto data = read_tsv(data_path("divergence_points.tsv"));
    const auto ref = read_tsv(data_path("divergence_points.ref.tsv"));
    for (const auto& row : ref.rows) {
        DivergenceOptions options;
        options.residuals =
            row[0] == "relative" ? DivergenceResiduals::relative : DivergenceResiduals::linear;
        const auto fit = fit_divergence(data.column("mu"), data.column("tbar"),
                                        data.column("tbar_lo"), data.column("tbar_hi"), options);
        ASSERT_TRUE(fit.ok()) << row[0] << ": " << fit.message;
        // Issue 4's bound: 1e-6 relative against an independent least-squares reference.
        EXPECT_LT(rel(fit.mu_c, std::stod(row[1])), 1e-6) << row[0];
        EXPECT_LT(rel(fit.alpha, std::stod(row[2])), 1e-6) << row[0];
        EXPECT_LT(rel(fit.t0, std::stod(row[3])), 1e-6) << row[0];
        EXPECT_LT(rel(fit.A, std::stod(row[4])), 1e-6) << row[0];
        EXPECT_LT(rel(fit.chi2, std::stod(row[5])), 1e-6) << row[0];
        EXPECT_TRUE(fit.weighted);
        EXPECT_TRUE(fit.std_errors_defined);
        EXPECT_EQ(fit.dof, 4);
    }
}

TEST(DivergenceFit, RecoversExactParametersWithoutNoiseForAlphaUpToFive) {
    const std::vector<double> mu{0.20, 0.24, 0.27, 0.29, 0.30, 0.305, 0.308};
    for (double alpha : {0.5, 1.0, 2.0, 5.0}) {
        const auto p = exact_points(mu, 0.31, alpha, 100.0, 3.0);
        for (auto mode : {DivergenceResiduals::relative, DivergenceResiduals::linear}) {
            DivergenceOptions options;
            options.residuals = mode;
            const auto fit = fit_divergence(p.mu, p.tbar, {}, {}, options);
            ASSERT_TRUE(fit.ok()) << alpha << " " << fit.message;
            // Noise-free data: the optimum is exact up to the optimisers' tolerances.
            EXPECT_LT(rel(fit.mu_c, 0.31), 1e-7) << alpha;
            EXPECT_LT(rel(fit.alpha, alpha), 1e-6) << alpha;
            EXPECT_LT(rel(fit.A, 3.0), 1e-5) << alpha;
            EXPECT_LT(std::abs(fit.t0 - 100.0), 1e-4 * 100.0) << alpha;
        }
    }
}

TEST(DivergenceFit, NoisyFitsCoverTheTruthWithinTheirStandardErrors) {
    // 200 noisy data sets (5% log-normal noise, weights from the true noise): the fitted mu_c
    // lies within 2 standard errors of the truth in ~95% of them.
    std::mt19937_64 rng(17);
    std::normal_distribution<double> noise(0.0, 0.05);
    const std::vector<double> mu{0.30, 0.315, 0.325, 0.333, 0.339, 0.343, 0.346, 0.348};
    int covered = 0, fitted = 0;
    for (int k = 0; k < 200; ++k) {
        auto p = exact_points(mu, 0.35, 1.3, 500.0, 2.0);
        std::vector<double> lo, hi;
        for (auto& y : p.tbar) {
            y *= std::exp(noise(rng));
            lo.push_back(y * std::exp(-1.959963984540054 * 0.05));
            hi.push_back(y * std::exp(1.959963984540054 * 0.05));
        }
        const auto fit = fit_divergence(p.mu, p.tbar, lo, hi);
        if (!fit.ok())
            continue;
        ++fitted;
        covered += std::abs(fit.mu_c - 0.35) < 2.0 * fit.se_mu_c;
    }
    EXPECT_GE(fitted, 190);
    // 2 sigma: 95.4% nominal; linearised errors of a nonlinear fit, binomial sd 1.5%.
    EXPECT_GT(covered, 0.88 * fitted);
    EXPECT_LT(covered, 0.995 * fitted);
}

TEST(DivergenceFit, FixedT0AndNoDegreesOfFreedom) {
    const std::vector<double> mu{0.1, 0.2, 0.25, 0.28};
    const auto p = exact_points(mu, 0.3, 1.0, 0.0, 5.0);
    DivergenceOptions options;
    options.fix_t0 = true;
    options.t0_value = 0.0;
    const auto fit = fit_divergence(p.mu, p.tbar, {}, {}, options);
    ASSERT_TRUE(fit.ok()) << fit.message;
    EXPECT_EQ(fit.dof, 1);
    EXPECT_LT(rel(fit.mu_c, 0.3), 1e-7);
    EXPECT_EQ(fit.t0, 0.0);
    // Four free parameters on four points: a defined fit, undefined standard errors (not 0).
    const auto exact = fit_divergence(p.mu, p.tbar);
    EXPECT_EQ(exact.dof, 0);
    EXPECT_FALSE(exact.std_errors_defined);
    EXPECT_NE(exact.message.find("standard errors undefined"), std::string::npos);
    // Three points and four parameters: an error.
    const std::vector<double> three{0.1, 0.2, 0.25};
    const std::vector<double> y3{1, 2, 3};
    EXPECT_EQ(fit_divergence(three, y3).status, FitStatus::invalid_input);
}

TEST(DivergenceFit, PointsExtremelyCloseToMuC) {
    const std::vector<double> mu{0.3, 0.34, 0.349, 0.3499, 0.34999};
    const auto p = exact_points(mu, 0.35, 1.0, 10.0, 1.0);
    const auto fit = fit_divergence(p.mu, p.tbar);
    ASSERT_TRUE(fit.ok()) << fit.message;
    EXPECT_GT(fit.mu_c, 0.34999);
    EXPECT_LT(rel(fit.mu_c, 0.35), 1e-8);
    EXPECT_TRUE(std::isfinite(fit.se_alpha));
}

TEST(DivergenceFit, BadInputIsNamed) {
    const std::vector<double> mu{0.1, 0.2, 0.3, 0.35, 0.36};
    const std::vector<double> bad{1, 2, -3, 4, 5};
    const auto f = fit_divergence(mu, bad);
    EXPECT_EQ(f.status, FitStatus::invalid_input);
    EXPECT_NE(f.message.find("point 3"), std::string::npos) << f.message;
    const std::vector<double> same(5, 0.2);
    const std::vector<double> y{1, 2, 3, 4, 5};
    EXPECT_EQ(fit_divergence(same, y).status, FitStatus::invalid_input);
    const std::vector<double> lo{1, 2, 3};
    EXPECT_EQ(fit_divergence(mu, y, lo, lo).status, FitStatus::invalid_input);
    // tbar falling with mu: no divergence, reported, no NaN.
    const std::vector<double> falling{5, 4, 3, 2, 1};
    const auto d = fit_divergence(mu, falling);
    EXPECT_NE(d.status, FitStatus::ok);
    EXPECT_TRUE(std::isfinite(d.mu_c) && std::isfinite(d.alpha));
}
