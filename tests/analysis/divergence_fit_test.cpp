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
// Intervals tbar e^(-+z sigma) around each point (95%: z = 1.96).
void set_intervals(const std::vector<double>& tbar, double sigma, std::vector<double>& lo,
                   std::vector<double>& hi) {
    const double z = 1.959963984540054;
    lo.clear();
    hi.clear();
    for (double y : tbar) {
        lo.push_back(y * std::exp(-z * sigma));
        hi.push_back(y * std::exp(z * sigma));
    }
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

// Side errors (postprocess powerlaw --side-errors): on asymmetric intervals (3 times as long
// above the point as below) against scipy's least_squares with the same piecewise weights
// (tests/data/make_reference.py), issue 4's 1e-6; and on symmetric ones (in ln, as the
// relative residuals see them) the same fit as without them: the sigmas then differ only in
// rounding, which the stopping rule turns into up to ~5e-9 in alpha (bound 1e-7).
TEST(DivergenceFit, SideErrorsMatchScipyAndReduceToTheSymmetricFit) {
    const auto data = read_tsv(data_path("divergence_side_errors.tsv"));
    const auto ref = read_tsv(data_path("divergence_side_errors.ref.tsv"));
    DivergenceOptions options;
    options.side_errors = true;
    const auto fit = fit_divergence(data.column("mu"), data.column("tbar"), data.column("tbar_lo"),
                                    data.column("tbar_hi"), options);
    ASSERT_TRUE(fit.ok()) << fit.message;
    EXPECT_LT(rel(fit.mu_c, ref.column("mu_c")[0]), 1e-6);
    EXPECT_LT(rel(fit.alpha, ref.column("alpha")[0]), 1e-6);
    EXPECT_LT(rel(fit.t0, ref.column("t0")[0]), 1e-6);
    EXPECT_LT(rel(fit.A, ref.column("A")[0]), 1e-6);
    EXPECT_LT(rel(fit.chi2, ref.column("chi2")[0]), 1e-6);
    // Without side errors the same intervals give another optimum (the weights differ).
    const auto plain = fit_divergence(data.column("mu"), data.column("tbar"),
                                      data.column("tbar_lo"), data.column("tbar_hi"));
    ASSERT_TRUE(plain.ok());
    EXPECT_GT(rel(plain.chi2, fit.chi2), 1e-3);

    const auto sym = read_tsv(data_path("divergence_points.tsv"));
    std::vector<double> lo, hi;
    for (std::size_t i = 0; i < sym.rows.size(); ++i) { // the geometric centre is tbar
        const double w = std::log(sym.column("tbar_hi")[i] / sym.column("tbar_lo")[i]) / 2;
        lo.push_back(sym.column("tbar")[i] * std::exp(-w));
        hi.push_back(sym.column("tbar")[i] * std::exp(w));
    }
    const auto a = fit_divergence(sym.column("mu"), sym.column("tbar"), lo, hi);
    const auto b = fit_divergence(sym.column("mu"), sym.column("tbar"), lo, hi, options);
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_LT(rel(a.mu_c, b.mu_c), 1e-7);
    EXPECT_LT(rel(a.alpha, b.alpha), 1e-7);
    EXPECT_LT(rel(a.chi2, b.chi2), 1e-7);
    // A point outside its own interval cannot say which side is which.
    std::vector<double> bad_lo = lo;
    bad_lo[2] = sym.column("tbar")[2] * 1.01;
    std::vector<double> bad_hi = hi;
    bad_hi[2] = sym.column("tbar")[2] * 1.5;
    const auto c = fit_divergence(sym.column("mu"), sym.column("tbar"), bad_lo, bad_hi, options);
    EXPECT_FALSE(c.ok());
    EXPECT_NE(c.message.find("outside its interval"), std::string::npos) << c.message;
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

namespace {
// The law mu_c 0.40, alpha 1, t0 2000, A 300 at mu, each mean times e^noise (the caller's
// distribution, so that its draws continue from set to set), with intervals from the true noise.
Points noisy_points(const std::vector<double>& mu, std::normal_distribution<double>& noise,
                    std::mt19937_64& rng, std::vector<double>& lo, std::vector<double>& hi) {
    auto p = exact_points(mu, 0.40, 1.0, 2000.0, 300.0);
    for (auto& y : p.tbar)
        y *= std::exp(noise(rng));
    set_intervals(p.tbar, noise.stddev(), lo, hi);
    return p;
}
struct Coverage {
    int fitted = 0, profile = 0, wald = 0;
};
// Noisy data sets with log-normal noise of sd `sigma` and intervals from the true noise; how
// often the profile interval (chi^2 + z^2) and z se cover mu_c.
Coverage profile_coverage(const std::vector<double>& mu, double sigma, int sets,
                          std::uint64_t seed) {
    const double z = 1.959963984540054;
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> noise(0.0, sigma);
    Coverage c;
    for (int k = 0; k < sets; ++k) {
        std::vector<double> lo, hi;
        const auto p = noisy_points(mu, noise, rng, lo, hi);
        const auto fit = fit_divergence(p.mu, p.tbar, lo, hi);
        if (!fit.ok() || !fit.std_errors_defined)
            continue;
        const auto profile = profile_mu_c(p.mu, p.tbar, lo, hi, fit, z * z);
        EXPECT_TRUE(profile.ok()) << profile.message;
        if (!profile.ok())
            continue;
        EXPECT_LE(profile.low, fit.mu_c);
        EXPECT_GE(profile.high, fit.mu_c);
        ++c.fitted;
        c.profile += profile.low <= 0.40 && 0.40 <= profile.high;
        c.wald += std::abs(fit.mu_c - 0.40) <= z * fit.se_mu_c;
    }
    return c;
}
} // namespace

TEST(DivergenceFit, ProfileIntervalKeepsItsLevelNearTheDivergence) {
    // Points like an adaptive campaign's: the top one 0.006 below mu_c, 15% noise on each
    // mean. chi^2 is far from quadratic in mu_c there; the profile interval keeps its level
    // (here z se does too, 283 of 300; in the campaign, with stopping at a target width and
    // censored means, it does not: docs/campaign.md).
    const std::vector<double> mu{0.15, 0.245, 0.30, 0.34, 0.36, 0.377, 0.394};
    const Coverage c = profile_coverage(mu, 0.15, 300, 23);
    std::printf("near the divergence: profile covers %d, z se %d, of %d fits\n", c.profile, c.wald,
                c.fitted);
    ASSERT_GE(c.fitted, 270);
    // 95% nominal; binomial sd 1.3% at 300 sets: 0.92 is more than 2 sd below.
    EXPECT_GT(c.profile, 0.92 * c.fitted);
    EXPECT_LT(c.profile, 0.99 * c.fitted);
}

TEST(DivergenceFit, ProfileIntervalIsTheLinearisedOneWhenChi2IsQuadratic) {
    // Precise means far from mu_c: chi^2 is nearly quadratic over the interval, so the profile
    // limits sit at mu_c -+ z se to within 5% (the asymmetry falls with the interval: it is
    // -9%/+11% at a 0.2% error per point, mu_c 0.06 above the last, -2.4%/+2.5% at 0.05%).
    const double z = 1.959963984540054, sigma = 0.0005;
    const std::vector<double> mu{0.10, 0.15, 0.20, 0.25, 0.28, 0.30, 0.32, 0.34};
    auto p = exact_points(mu, 0.40, 1.0, 2000.0, 300.0);
    std::vector<double> lo, hi;
    set_intervals(p.tbar, sigma, lo, hi);
    const auto fit = fit_divergence(p.mu, p.tbar, lo, hi);
    ASSERT_TRUE(fit.ok()) << fit.message;
    const auto profile = profile_mu_c(p.mu, p.tbar, lo, hi, fit, z * z);
    ASSERT_TRUE(profile.ok()) << profile.message;
    EXPECT_FALSE(profile.low_at_bound);
    EXPECT_FALSE(profile.high_open);
    std::printf("profile -%.6f +%.6f, z se %.6f\n", fit.mu_c - profile.low, profile.high - fit.mu_c,
                z * fit.se_mu_c);
    EXPECT_NEAR(fit.mu_c - profile.low, z * fit.se_mu_c, 0.05 * z * fit.se_mu_c);
    EXPECT_NEAR(profile.high - fit.mu_c, z * fit.se_mu_c, 0.05 * z * fit.se_mu_c);
}

TEST(DivergenceFit, ProfileIntervalMatchesScipyOnTheSameData) {
    const auto data = read_tsv(data_path("divergence_points.tsv"));
    const auto ref = read_tsv(data_path("divergence_profile.ref.tsv"));
    ASSERT_EQ(ref.rows.size(), 1u);
    const double delta = std::stod(ref.rows[0][1]);
    const auto fit = fit_divergence(data.column("mu"), data.column("tbar"), data.column("tbar_lo"),
                                    data.column("tbar_hi"));
    ASSERT_TRUE(fit.ok()) << fit.message;
    const auto profile = profile_mu_c(data.column("mu"), data.column("tbar"), data.column("tbar_lo"),
                                      data.column("tbar_hi"), fit, delta);
    ASSERT_TRUE(profile.ok()) << profile.message;
    // The limits' distance from the largest mu (0.348), against scipy's least_squares per
    // held mu_c and brentq: 1e-4 relative (our bisection stops at 1e-5 in ln(gap)).
    const double mu_max = 0.348;
    EXPECT_LT(rel(profile.low - mu_max, std::stod(ref.rows[0][2]) - mu_max), 1e-4);
    EXPECT_LT(rel(profile.high - mu_max, std::stod(ref.rows[0][3]) - mu_max), 1e-4);
    std::printf("profile [%.10f, %.10f], scipy [%s, %s]\n", profile.low, profile.high,
                ref.rows[0][2].c_str(), ref.rows[0][3].c_str());
}

TEST(DivergenceFit, ProfileOfNoFitOrABadThresholdIsRefused) {
    const std::vector<double> mu{0.1, 0.2, 0.3, 0.35, 0.38};
    const auto p = exact_points(mu, 0.40, 1.0, 2000.0, 300.0);
    const auto fit = fit_divergence(p.mu, p.tbar);
    ASSERT_TRUE(fit.ok()) << fit.message;
    EXPECT_EQ(profile_mu_c(p.mu, p.tbar, {}, {}, fit, 0.0).status, FitStatus::invalid_input);
    EXPECT_EQ(profile_mu_c(p.mu, p.tbar, {}, {}, fit, NAN).status, FitStatus::invalid_input);
    DivergenceFit none;
    EXPECT_FALSE(profile_mu_c(p.mu, p.tbar, {}, {}, none, 3.84).ok());
    EXPECT_TRUE(profile_mu_c(p.mu, p.tbar, {}, {}, fit, 3.84).ok());
}

// The profile interval of alpha (profile_alpha): against scipy on the same points, with mu_c
// free and held; and its level where alpha, mu_c and t0 trade against one another.
TEST(DivergenceFit, AlphaProfileMatchesScipyWithMuCFreeAndHeld) {
    const auto data = read_tsv(data_path("divergence_points.tsv"));
    const auto ref = read_tsv(data_path("divergence_alpha_profile.ref.tsv"));
    ASSERT_EQ(ref.rows.size(), 2u);
    for (const auto& row : ref.rows) {
        DivergenceOptions options;
        if (row[0] != "free") {
            options.fix_mu_c = true;
            options.mu_c_value = std::stod(row[0]);
        }
        const auto fit = fit_divergence(data.column("mu"), data.column("tbar"),
                                        data.column("tbar_lo"), data.column("tbar_hi"), options);
        ASSERT_TRUE(fit.ok()) << fit.message;
        EXPECT_LT(rel(fit.alpha, std::stod(row[2])), 1e-6) << row[0];
        const auto profile =
            profile_alpha(data.column("mu"), data.column("tbar"), data.column("tbar_lo"),
                          data.column("tbar_hi"), fit, std::stod(row[1]), options);
        ASSERT_TRUE(profile.ok()) << profile.message;
        EXPECT_FALSE(profile.low_at_bound || profile.high_open) << row[0];
        // scipy's least_squares per held alpha from 30 starts and brentq to 1e-12; ours
        // bisects to 1e-6: 1e-5 relative.
        EXPECT_LT(rel(profile.low, std::stod(row[3])), 1e-5) << row[0];
        EXPECT_LT(rel(profile.high, std::stod(row[4])), 1e-5) << row[0];
        std::printf("mu_c %s: alpha %.6f, profile [%.8f, %.8f], scipy [%s, %s], z se %.6f\n",
                    row[0].c_str(), fit.alpha, profile.low, profile.high, row[3].c_str(),
                    row[4].c_str(), 1.959963984540054 * fit.se_alpha);
    }
}

TEST(DivergenceFit, AlphaProfileIsTheLinearisedOneWhenChi2IsQuadratic) {
    // The precise means of ProfileIntervalIsTheLinearisedOneWhenChi2IsQuadratic: the limits
    // sit at alpha -+ z se to within 5%.
    const double z = 1.959963984540054, sigma = 0.0005;
    const std::vector<double> mu{0.10, 0.15, 0.20, 0.25, 0.28, 0.30, 0.32, 0.34};
    auto p = exact_points(mu, 0.40, 1.0, 2000.0, 300.0);
    std::vector<double> lo, hi;
    set_intervals(p.tbar, sigma, lo, hi);
    const auto fit = fit_divergence(p.mu, p.tbar, lo, hi);
    ASSERT_TRUE(fit.ok()) << fit.message;
    const auto profile = profile_alpha(p.mu, p.tbar, lo, hi, fit, z * z);
    ASSERT_TRUE(profile.ok()) << profile.message;
    EXPECT_NEAR(fit.alpha - profile.low, z * fit.se_alpha, 0.05 * z * fit.se_alpha);
    EXPECT_NEAR(profile.high - fit.alpha, z * fit.se_alpha, 0.05 * z * fit.se_alpha);
}

TEST(DivergenceFit, AlphaProfileKeepsItsLevelNearTheDivergence) {
    // profile_coverage's law and points (mu_c 0.40, alpha 1, t0 2000, A 300, 15% noise on
    // each mean, the top point 0.006 below mu_c). Counted: how often the profile interval
    // and alpha -+ z se cover alpha = 1.
    const double z = 1.959963984540054, sigma = 0.15;
    const std::vector<double> mu{0.15, 0.245, 0.30, 0.34, 0.36, 0.377, 0.394};
    std::mt19937_64 rng(29);
    std::normal_distribution<double> noise(0.0, sigma);
    int fitted = 0, profile_covers = 0, wald_covers = 0, open = 0;
    for (int k = 0; k < 200; ++k) {
        std::vector<double> lo, hi;
        const auto p = noisy_points(mu, noise, rng, lo, hi);
        const auto fit = fit_divergence(p.mu, p.tbar, lo, hi);
        if (!fit.ok() || !fit.std_errors_defined)
            continue;
        const auto profile = profile_alpha(p.mu, p.tbar, lo, hi, fit, z * z);
        EXPECT_TRUE(profile.ok()) << profile.message;
        if (!profile.ok())
            continue;
        EXPECT_LE(profile.low, fit.alpha * (1 + 1e-9));
        EXPECT_GE(profile.high, fit.alpha * (1 - 1e-9));
        ++fitted;
        open += profile.high_open;
        profile_covers += profile.low <= 1.0 && 1.0 <= profile.high;
        wald_covers += std::abs(fit.alpha - 1.0) <= z * fit.se_alpha;
    }
    std::printf("alpha near the divergence: profile covers %d (%d open above), z se %d, of %d\n",
                profile_covers, open, wald_covers, fitted);
    ASSERT_GE(fitted, 180);
    // 95% nominal; binomial sd 1.5% at 200 sets: 0.91 is more than 2 sd below.
    EXPECT_GT(profile_covers, 0.91 * fitted);
    EXPECT_LT(profile_covers, 0.995 * fitted);
}

TEST(DivergenceFit, AlphaProfileRefusesWhatItCannotProfile) {
    const std::vector<double> mu{0.1, 0.2, 0.3, 0.35, 0.38};
    const auto p = exact_points(mu, 0.40, 1.0, 2000.0, 300.0);
    const auto fit = fit_divergence(p.mu, p.tbar);
    ASSERT_TRUE(fit.ok()) << fit.message;
    EXPECT_EQ(profile_alpha(p.mu, p.tbar, {}, {}, fit, 0.0).status, FitStatus::invalid_input);
    EXPECT_EQ(profile_alpha(p.mu, p.tbar, {}, {}, fit, NAN).status, FitStatus::invalid_input);
    DivergenceFit none;
    EXPECT_FALSE(profile_alpha(p.mu, p.tbar, {}, {}, none, 3.84).ok());
    // mu_c and t0 both held: only A would be free.
    DivergenceOptions options;
    options.fix_mu_c = true;
    options.mu_c_value = 0.40;
    options.fix_t0 = true;
    options.t0_value = 2000.0;
    const auto held = fit_divergence(p.mu, p.tbar, {}, {}, options);
    ASSERT_TRUE(held.ok()) << held.message;
    const auto refused = profile_alpha(p.mu, p.tbar, {}, {}, held, 3.84, options);
    EXPECT_EQ(refused.status, FitStatus::invalid_input);
    EXPECT_NE(refused.message.find("both held"), std::string::npos);
}

TEST(DivergenceFit, T0RangeMatchesScipyAndContainsTheFreeFit) {
    const auto data = read_tsv(data_path("divergence_points.tsv"));
    const auto& mu = data.column("mu");
    const auto& tbar = data.column("tbar");
    const auto& lo = data.column("tbar_lo");
    const auto& hi = data.column("tbar_hi");
    // A range that excludes the free optimum (t0 = 502): t0 ends on its bound, and the fit and
    // both profiles (t0 bounded, the rest free) are scipy's bounded least_squares'.
    const auto ref = read_tsv(data_path("divergence_t0_range.ref.tsv"));
    ASSERT_EQ(ref.rows.size(), 1u);
    const auto& r = ref.rows[0];
    DivergenceOptions options;
    options.t0_min = std::stod(r[0]);
    options.t0_max = std::stod(r[1]);
    const auto fit = fit_divergence(mu, tbar, lo, hi, options);
    ASSERT_TRUE(fit.ok()) << fit.message;
    EXPECT_LT(rel(fit.mu_c, std::stod(r[2])), 1e-6);
    EXPECT_LT(rel(fit.alpha, std::stod(r[3])), 1e-6);
    EXPECT_LT(rel(fit.t0, std::stod(r[4])), 1e-9); // on the bound
    EXPECT_LT(rel(fit.chi2, std::stod(r[6])), 1e-8);
    EXPECT_NE(fit.message.find("t0 in [520, 560]"), std::string::npos) << fit.message;
    const double delta = std::stod(r[7]);
    const auto mu_c = profile_mu_c(mu, tbar, lo, hi, fit, delta, options);
    const auto alpha = profile_alpha(mu, tbar, lo, hi, fit, delta, options);
    ASSERT_TRUE(mu_c.ok() && alpha.ok()) << mu_c.message << alpha.message;
    // Bisection to 1e-5 (mu_c's gap) and 1e-6 (alpha) against brentq: 1e-5 relative.
    EXPECT_LT(rel(mu_c.low, std::stod(r[8])), 1e-5);
    EXPECT_LT(rel(mu_c.high, std::stod(r[9])), 1e-5);
    EXPECT_LT(rel(alpha.low, std::stod(r[10])), 1e-5);
    EXPECT_LT(rel(alpha.high, std::stod(r[11])), 1e-5);
    std::printf("t0 in [%g, %g]: mu_c %.6f [%.6f, %.6f], alpha %.5f [%.5f, %.5f]\n",
                options.t0_min, options.t0_max, fit.mu_c, mu_c.low, mu_c.high, fit.alpha,
                alpha.low, alpha.high);
    // A range holding the free optimum is no constraint: the free fit (its reference values).
    const auto free_ref = read_tsv(data_path("divergence_points.ref.tsv"));
    DivergenceOptions wide;
    wide.t0_min = 300.0;
    wide.t0_max = 580.0;
    const auto inside = fit_divergence(mu, tbar, lo, hi, wide);
    ASSERT_TRUE(inside.ok()) << inside.message;
    EXPECT_LT(rel(inside.mu_c, std::stod(free_ref.rows[0][1])), 1e-6);
    EXPECT_LT(rel(inside.alpha, std::stod(free_ref.rows[0][2])), 1e-6);
    EXPECT_LT(rel(inside.t0, std::stod(free_ref.rows[0][3])), 1e-5);
}

TEST(DivergenceFit, T0RangeRefusesWhatIsNotARange) {
    const std::vector<double> mu{0.1, 0.2, 0.3, 0.35, 0.38};
    const auto p = exact_points(mu, 0.40, 1.0, 2000.0, 300.0);
    auto message_of = [&](double t0_min, double t0_max, bool fix) {
        DivergenceOptions options;
        options.t0_min = t0_min;
        options.t0_max = t0_max;
        options.fix_t0 = fix;
        options.t0_value = 1000.0;
        const auto fit = fit_divergence(p.mu, p.tbar, {}, {}, options);
        EXPECT_EQ(fit.status, FitStatus::invalid_input) << t0_min << " " << t0_max;
        return fit.message;
    };
    EXPECT_NE(message_of(900, 800, false).find("0 <= t0_min < t0_max"), std::string::npos);
    EXPECT_NE(message_of(-1, 800, false).find("0 <= t0_min < t0_max"), std::string::npos);
    EXPECT_NE(message_of(NAN, 800, false).find("0 <= t0_min < t0_max"), std::string::npos);
    EXPECT_NE(message_of(500, 800, true).find("either held or fitted in a range"),
              std::string::npos);
    // The smallest mean is 2000 + 300 / 0.3 = 3000: a range from there leaves no t0.
    EXPECT_NE(message_of(3000, 4000, false).find("not below every tbar"), std::string::npos);
    // A range reaching past the smallest mean is cut there, and the law is recovered.
    DivergenceOptions options;
    options.t0_min = 1500.0;
    options.t0_max = 1e9;
    const auto fit = fit_divergence(p.mu, p.tbar, {}, {}, options);
    ASSERT_TRUE(fit.ok()) << fit.message;
    EXPECT_NEAR(fit.t0, 2000.0, 1e-3);
}

TEST(DivergenceFit, AlphaProfileSaysWhenAlphaHasNoUpperLimit) {
    // Five points far below mu_c with 30% errors: a larger alpha with a larger mu_c and t0
    // fits as well up to alpha_max, so the interval is open above (and z se says nothing of
    // that); with mu_c held at the truth and 5% errors the same points bound alpha.
    const double z = 1.959963984540054, sigma = 0.3;
    const std::vector<double> mu{0.10, 0.15, 0.20, 0.25, 0.28};
    const auto p = exact_points(mu, 0.40, 1.0, 2000.0, 300.0);
    std::vector<double> lo, hi;
    set_intervals(p.tbar, sigma, lo, hi);
    const auto fit = fit_divergence(p.mu, p.tbar, lo, hi);
    ASSERT_TRUE(fit.ok()) << fit.message;
    const auto profile = profile_alpha(p.mu, p.tbar, lo, hi, fit, z * z);
    ASSERT_TRUE(profile.ok()) << profile.message;
    EXPECT_TRUE(profile.high_open) << profile.high;
    EXPECT_NE(profile.message.find("no upper limit"), std::string::npos);
    DivergenceOptions options;
    options.fix_mu_c = true;
    options.mu_c_value = 0.40;
    set_intervals(p.tbar, 0.05, lo, hi);
    const auto held = fit_divergence(p.mu, p.tbar, lo, hi, options);
    ASSERT_TRUE(held.ok()) << held.message;
    const auto bounded = profile_alpha(p.mu, p.tbar, lo, hi, held, z * z, options);
    ASSERT_TRUE(bounded.ok()) << bounded.message;
    EXPECT_FALSE(bounded.high_open);
    EXPECT_LE(bounded.low, 1.0);
    EXPECT_GE(bounded.high, 1.0);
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

// mu_c held (DivergenceOptions::fix_mu_c, postprocess powerlaw --fix-mu-c): the exponent given
// a critical point measured another way.
TEST(DivergenceFit, HeldMuCAtTheTruthRecoversTheRestExactly) {
    const std::vector<double> mu{0.20, 0.24, 0.27, 0.29, 0.30, 0.305};
    for (double alpha : {0.3, 1.0, 3.0}) {
        const auto p = exact_points(mu, 0.31, alpha, 100.0, 3.0);
        DivergenceOptions options;
        options.fix_mu_c = true;
        options.mu_c_value = 0.31;
        const auto fit = fit_divergence(p.mu, p.tbar, {}, {}, options);
        ASSERT_TRUE(fit.ok()) << alpha << " " << fit.message;
        EXPECT_EQ(fit.mu_c, 0.31);
        EXPECT_EQ(fit.se_mu_c, 0.0);
        EXPECT_EQ(fit.dof, 3); // six points, three parameters
        // Noise-free data: exact up to BOBYQA's tolerances (xtol 1e-10 relative).
        EXPECT_LT(rel(fit.alpha, alpha), 1e-6) << alpha;
        EXPECT_LT(rel(fit.A, 3.0), 1e-5) << alpha;
        EXPECT_LT(std::abs(fit.t0 - 100.0), 1e-4 * 100.0) << alpha;
        EXPECT_NE(fit.message.find("mu_c fixed"), std::string::npos);
    }
}

TEST(DivergenceFit, HeldMuCAtTheFreeOptimumIsTheFreeFitWithASmallerAlphaError) {
    // Noisy points (5% log-normal, fixed seed) with their intervals: held at the free fit's
    // mu_c, the held fit is the free fit (same alpha, t0, A, chi^2), and its alpha error is
    // the conditional one, never larger than the free fit's marginal error (a Schur
    // complement of the same J^T J).
    const std::vector<double> mu{0.20, 0.23, 0.26, 0.28, 0.29, 0.30, 0.305, 0.308};
    auto p = exact_points(mu, 0.31, 1.0, 200.0, 20.0);
    std::mt19937_64 rng(7);
    std::normal_distribution<double> noise(0.0, 0.05);
    std::vector<double> lo, hi;
    for (double& y : p.tbar) {
        y *= std::exp(noise(rng));
        lo.push_back(y * std::exp(-1.96 * 0.05));
        hi.push_back(y * std::exp(1.96 * 0.05));
    }
    const auto free_fit = fit_divergence(p.mu, p.tbar, lo, hi);
    ASSERT_TRUE(free_fit.ok()) << free_fit.message;
    DivergenceOptions options;
    options.fix_mu_c = true;
    options.mu_c_value = free_fit.mu_c;
    const auto held = fit_divergence(p.mu, p.tbar, lo, hi, options);
    ASSERT_TRUE(held.ok()) << held.message;
    EXPECT_LT(rel(held.alpha, free_fit.alpha), 1e-5);
    EXPECT_LT(rel(held.A, free_fit.A), 1e-4);
    EXPECT_LT(rel(held.chi2, free_fit.chi2), 1e-6);
    EXPECT_EQ(held.dof, free_fit.dof + 1);
    ASSERT_TRUE(held.std_errors_defined && free_fit.std_errors_defined);
    EXPECT_GT(held.se_alpha, 0.0);
    EXPECT_LE(held.se_alpha, free_fit.se_alpha * (1 + 1e-9));
}

TEST(DivergenceFit, HeldMuCMatchesScipyLeastSquaresOnTheSameData) {
    // tests/data/make_reference.py: scipy least_squares (trf, then lm) of (alpha, ln A, t0)
    // at mu_c = 0.352 and 0.36, weighted, both residual modes; se_alpha from (J^T J)^-1.
    const auto data = read_tsv(data_path("divergence_points.tsv"));
    const auto ref = read_tsv(data_path("divergence_held.ref.tsv"));
    ASSERT_EQ(ref.rows.size(), 4u);
    for (const auto& row : ref.rows) {
        DivergenceOptions options;
        options.fix_mu_c = true;
        options.mu_c_value = std::stod(row[0]);
        options.residuals =
            row[1] == "relative" ? DivergenceResiduals::relative : DivergenceResiduals::linear;
        const auto fit = fit_divergence(data.column("mu"), data.column("tbar"),
                                        data.column("tbar_lo"), data.column("tbar_hi"), options);
        ASSERT_TRUE(fit.ok()) << row[0] << " " << row[1] << ": " << fit.message;
        // Issue 4's bound for the fit (1e-6 relative against an independent least squares);
        // the error's from the same J^T J at the optimum, 1e-4 (it moves with the optimum's
        // last digits).
        EXPECT_LT(rel(fit.alpha, std::stod(row[2])), 1e-6) << row[0] << " " << row[1];
        EXPECT_LT(rel(fit.t0, std::stod(row[3])), 1e-6) << row[0] << " " << row[1];
        EXPECT_LT(rel(fit.A, std::stod(row[4])), 1e-5) << row[0] << " " << row[1];
        EXPECT_LT(rel(fit.chi2, std::stod(row[5])), 1e-6) << row[0] << " " << row[1];
        EXPECT_LT(rel(fit.se_alpha, std::stod(row[6])), 1e-4) << row[0] << " " << row[1];
        EXPECT_EQ(fit.dof, 5);
    }
}

TEST(DivergenceFit, HeldMuCMustLieAboveEveryPoint) {
    const std::vector<double> mu{0.1, 0.2, 0.25, 0.28};
    const auto p = exact_points(mu, 0.3, 1.0, 0.0, 5.0);
    DivergenceOptions options;
    options.fix_mu_c = true;
    for (double bad : {0.28, 0.2, std::nan("")}) {
        options.mu_c_value = bad;
        const auto fit = fit_divergence(p.mu, p.tbar, {}, {}, options);
        EXPECT_EQ(fit.status, FitStatus::invalid_input) << bad;
        EXPECT_NE(fit.message.find("fixed mu_c"), std::string::npos) << fit.message;
    }
    // Three points are enough for three parameters (no error then), two are not.
    options.mu_c_value = 0.3;
    const std::vector<double> three{0.1, 0.2, 0.25};
    const auto p3 = exact_points(three, 0.3, 1.0, 0.0, 5.0);
    EXPECT_EQ(fit_divergence(p3.mu, p3.tbar, {}, {}, options).dof, 0);
    const std::vector<double> two{0.1, 0.2};
    const auto p2 = exact_points(two, 0.3, 1.0, 0.0, 5.0);
    EXPECT_EQ(fit_divergence(p2.mu, p2.tbar, {}, {}, options).status, FitStatus::invalid_input);
    // There is no profile of a held mu_c.
    const auto fit = fit_divergence(p.mu, p.tbar, {}, {}, options);
    EXPECT_FALSE(profile_mu_c(p.mu, p.tbar, {}, {}, fit, 3.84, options).ok());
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

// Issue 15: one point past the divergence among twelve. Below mu_c the points are exact
// (mu_c = 0.35, alpha = 1, t0 = 100, A = 20); above it the mean of the few arrested runs
// falls again (here to a third of the largest tbar). The screen must leave out exactly that
// point, and the fit of the rest recover the truth as an exact fit does (1e-6 relative).
TEST(DivergenceScreen, APointPastTheDivergenceIsLeftOutAndTheRestFitTheTruth) {
    std::vector<double> mu;
    for (int k = 0; k < 11; ++k)
        mu.push_back(0.1 + 0.0225 * k); // up to 0.325
    auto p = exact_points(mu, 0.35, 1.0, 100.0, 20.0);
    p.mu.push_back(0.37);
    p.tbar.push_back(p.tbar[10] / 3.0);
    const auto screen = screen_past_divergence(p.mu, p.tbar);
    ASSERT_EQ(screen.excluded.size(), 1u);
    EXPECT_EQ(screen.excluded[0], 11u);
    EXPECT_NE(screen.reasons[0].find("past the divergence"), std::string::npos);
    EXPECT_EQ(screen.kept.size(), 11u);
    std::vector<double> m, y;
    for (std::size_t i : screen.kept) {
        m.push_back(p.mu[i]);
        y.push_back(p.tbar[i]);
    }
    const auto fit = fit_divergence(m, y);
    ASSERT_TRUE(fit.ok()) << fit.message;
    EXPECT_LT(rel(fit.mu_c, 0.35), 1e-6);
    EXPECT_LT(rel(fit.alpha, 1.0), 1e-6);
    // With the point kept the same fit is far from the truth (what the screen is for).
    const auto wrecked = fit_divergence(p.mu, p.tbar);
    EXPECT_FALSE(wrecked.ok() && rel(wrecked.mu_c, 0.35) < 0.01) << wrecked.mu_c;
}

TEST(DivergenceScreen, FewArrestedRunsLeaveAPointOutAndMonotoneDataStay) {
    const std::vector<double> mu{0.1, 0.2, 0.25, 0.3, 0.33};
    const auto p = exact_points(mu, 0.35, 1.0, 100.0, 20.0);
    // Monotone, no counts: nothing to leave out.
    EXPECT_TRUE(screen_past_divergence(p.mu, p.tbar).excluded.empty());
    // The top point had 3 of 10 runs arrest: out, by the fraction (its tbar is the largest).
    const std::vector<double> fraction{1.0, 1.0, 1.0, 0.9, 0.3};
    const auto s = screen_past_divergence(p.mu, p.tbar, fraction);
    ASSERT_EQ(s.excluded.size(), 1u);
    EXPECT_EQ(s.excluded[0], 4u);
    EXPECT_NE(s.reasons[0].find("30%"), std::string::npos) << s.reasons[0];
    // Exactly at the threshold stays in; 0 turns the test off.
    DivergenceScreenOptions at_half{.min_arrested_fraction = 0.3};
    EXPECT_TRUE(screen_past_divergence(p.mu, p.tbar, fraction, at_half).excluded.empty());
    DivergenceScreenOptions off{.min_arrested_fraction = 0.0};
    EXPECT_TRUE(screen_past_divergence(p.mu, p.tbar, fraction, off).excluded.empty());
    // Empty input: nothing kept, nothing excluded, no crash.
    EXPECT_TRUE(screen_past_divergence({}, {}).kept.empty());
}
