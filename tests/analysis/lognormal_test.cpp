#include "support/tsv.hpp"

#include "analysis/lognormal.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

using namespace flowarrest::analysis;
using flowarrest::testing::data_path;
using flowarrest::testing::read_tsv;

namespace {
// Closed form: sums of logs in double precision, ~n ulps.
constexpr double kClosedFormTol = 1e-12;
// Against scipy (Nelder-Mead then BFGS at gtol 1e-11 on the same likelihood): the issue's
// bound, 1e-6 relative; both optima agree far better than that in practice.
constexpr double kReferenceTol = 1e-6;

double rel(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1.0); }

std::vector<std::uint8_t> flags(const std::vector<double>& v) {
    std::vector<std::uint8_t> out;
    for (double x : v)
        out.push_back(static_cast<std::uint8_t>(x != 0.0));
    return out;
}
} // namespace

TEST(Lognormal, UncensoredFitIsTheClosedForm) {
    std::mt19937_64 rng(3);
    std::lognormal_distribution<double> dist(4.0, 1.5);
    std::vector<double> t(500);
    for (auto& v : t)
        v = dist(rng);
    double sum = 0, sq = 0;
    for (double v : t)
        sum += std::log(v);
    const double m = sum / 500.0;
    for (double v : t)
        sq += (std::log(v) - m) * (std::log(v) - m);
    const double s = std::sqrt(sq / 500.0);
    const LognormalFit fit = fit_lognormal_censored(t);
    ASSERT_TRUE(fit.ok()) << fit.message;
    EXPECT_LT(rel(fit.m, m), kClosedFormTol);
    EXPECT_LT(rel(fit.s, s), kClosedFormTol);
    EXPECT_LT(rel(fit.se_m, s / std::sqrt(500.0)), kClosedFormTol);
    EXPECT_LT(rel(fit.median, std::exp(m)), kClosedFormTol);
    EXPECT_LT(rel(fit.mean, std::exp(m + 0.5 * s * s)), kClosedFormTol);
    // All-ones flags are the same as no flags.
    const std::vector<std::uint8_t> all(t.size(), 1);
    EXPECT_EQ(fit_lognormal_censored(t, all).m, fit.m);
}

TEST(Lognormal, CensoredFitMatchesScipyReference) {
    for (const char* name :
         {"lognormal_half_censored", "lognormal_mostly_censored", "lognormal_light_censoring"}) {
        const auto data = read_tsv(data_path(std::string(name) + ".tsv"));
        const auto ref = read_tsv(data_path(std::string(name) + ".ref.tsv"));
        const auto t = data.column("t");
        const auto arrested = flags(data.column("arrested"));
        const LognormalFit fit = fit_lognormal_censored(t, arrested);
        ASSERT_TRUE(fit.ok()) << name << ": " << fit.message;
        EXPECT_LT(rel(fit.m, ref.column("m")[0]), kReferenceTol) << name;
        EXPECT_LT(rel(fit.s, ref.column("s")[0]), kReferenceTol) << name;
        EXPECT_LT(rel(fit.log_likelihood, ref.column("log_likelihood")[0]), kReferenceTol) << name;
        EXPECT_GT(fit.n - fit.n_arrested, 0) << name;
    }
}

TEST(Lognormal, CensoredOptimumHasZeroGradientAndBeatsNeighbours) {
    const auto data = read_tsv(data_path("lognormal_half_censored.tsv"));
    const auto t = data.column("t");
    const auto arrested = flags(data.column("arrested"));
    const LognormalFit fit = fit_lognormal_censored(t, arrested);
    ASSERT_TRUE(fit.ok());
    const double h = 1e-4;
    for (double dm : {-h, h})
        EXPECT_LT(lognormal_log_likelihood(t, arrested, fit.m + dm, fit.s), fit.log_likelihood);
    for (double ds : {-h, h})
        EXPECT_LT(lognormal_log_likelihood(t, arrested, fit.m, fit.s + ds), fit.log_likelihood);
}

TEST(Lognormal, StandardErrorsCoverTheTruthAtTheNominalRate) {
    // 400 synthetic censored samples with known (m, s): m_hat +- 1.96 se should cover m in
    // 95% of them; binomial sd sqrt(.95 .05 / 400) = 1.1%, so [0.90, 0.99] is z > 4.
    std::mt19937_64 rng(11);
    std::lognormal_distribution<double> dist(2.0, 0.7);
    int covered_m = 0, covered_s = 0;
    const int trials = 400;
    for (int k = 0; k < trials; ++k) {
        std::vector<double> t(100);
        std::vector<std::uint8_t> a(100);
        for (std::size_t i = 0; i < t.size(); ++i) {
            const double v = dist(rng);
            a[i] = v < 12.0;
            t[i] = a[i] ? v : 12.0; // t_max = 12: about 15% censored
        }
        const LognormalFit fit = fit_lognormal_censored(t, a);
        ASSERT_TRUE(fit.ok()) << fit.message;
        covered_m += std::abs(fit.m - 2.0) < 1.96 * fit.se_m;
        covered_s += std::abs(fit.s - 0.7) < 1.96 * fit.se_s;
    }
    EXPECT_GT(covered_m, 0.90 * trials);
    EXPECT_LT(covered_m, 0.99 * trials);
    EXPECT_GT(covered_s, 0.90 * trials);
    EXPECT_LT(covered_s, 0.99 * trials);
}

TEST(Lognormal, MeanIntervalIsTheFittedMeanAndCoversTheTruth) {
    // Uncensored: the estimate is e^(m + s^2/2) of the closed-form fit, exactly.
    const std::vector<double> t0{3.0, 5.0, 8.0, 13.0, 21.0};
    const LognormalFit f0 = fit_lognormal_censored(t0);
    const MeanInterval i0 = lognormal_mean_interval(f0);
    ASSERT_TRUE(i0.ok);
    EXPECT_NEAR(i0.estimate, std::exp(f0.m + 0.5 * f0.s * f0.s), kClosedFormTol * i0.estimate);
    EXPECT_LT(i0.low, i0.estimate);
    EXPECT_GT(i0.high, i0.estimate);
    // Coverage with censoring: 400 samples of n = 50 from LN(2, 0.7), t_max = 12 (~15%
    // censored); true mean e^(2 + 0.245). A Wald interval is approximate at this n, so the
    // band is wider than the binomial spread (1.1%): [0.88, 0.99].
    std::mt19937_64 rng(12);
    std::lognormal_distribution<double> dist(2.0, 0.7);
    const double true_mean = std::exp(2.0 + 0.5 * 0.49);
    int covered = 0;
    const int trials = 400;
    for (int k = 0; k < trials; ++k) {
        std::vector<double> t(50);
        std::vector<std::uint8_t> a(50);
        for (std::size_t i = 0; i < t.size(); ++i) {
            const double v = dist(rng);
            a[i] = v < 12.0;
            t[i] = a[i] ? v : 12.0;
        }
        const MeanInterval iv = lognormal_mean_interval(fit_lognormal_censored(t, a));
        ASSERT_TRUE(iv.ok);
        covered += iv.low < true_mean && true_mean < iv.high;
    }
    std::printf("log-normal mean interval coverage: %.3f\n", covered / double(trials));
    EXPECT_GT(covered, 0.88 * trials);
    EXPECT_LT(covered, 0.99 * trials);
    // A failed fit (every run censored) gives no interval.
    const std::vector<double> tc{5.0, 5.0};
    const std::vector<std::uint8_t> none{0, 0};
    EXPECT_FALSE(lognormal_mean_interval(fit_lognormal_censored(tc, none)).ok);
}

namespace {
std::vector<double> split_numbers(const std::string& text) {
    std::vector<double> out;
    std::size_t start = 0;
    while (start < text.size()) {
        const std::size_t end = std::min(text.find(',', start), text.size());
        out.push_back(std::stod(text.substr(start, end - start)));
        start = end + 1;
    }
    return out;
}
} // namespace

TEST(Lognormal, MeanProfileIntervalMatchesScipyReference) {
    // tests/data/make_reference.py: scipy's bounded scalar minimisation over ln s and brentq
    // on theta, to 1e-13; the same 1e-6 relative bound as the MLE reference.
    const auto ref = read_tsv(data_path("lognormal_mean_profile.ref.tsv"));
    ASSERT_EQ(ref.rows.size(), 5u);
    for (std::size_t r = 0; r < ref.rows.size(); ++r) {
        const std::string name = ref.text("case")[r];
        std::vector<double> t;
        std::vector<std::uint8_t> a;
        if (ref.text("t")[r] == "file") {
            const auto data = read_tsv(data_path(name + ".tsv"));
            t = data.column("t");
            a = flags(data.column("arrested"));
        } else {
            t = split_numbers(ref.text("t")[r]);
            a = flags(split_numbers(ref.text("arrested")[r]));
        }
        const LognormalFit fit = fit_lognormal_censored(t, a);
        ASSERT_TRUE(fit.ok()) << name;
        const MeanInterval iv = lognormal_mean_profile_interval(t, a, fit);
        ASSERT_TRUE(iv.ok) << name;
        EXPECT_LT(rel(iv.estimate, ref.column("mean")[r]), kReferenceTol) << name;
        EXPECT_LT(rel(iv.low, ref.column("low")[r]), kReferenceTol) << name;
        EXPECT_LT(rel(iv.high, ref.column("high")[r]), kReferenceTol) << name;
    }
}

TEST(Lognormal, MeanProfileIntervalIsOpenWhenCensoringLeavesTheTailFree) {
    // One arrest at 50 and seven runs still flowing at 100: the likelihood allows a mean
    // beyond 1e3 times the estimate at 95%, so there is a lower limit and no upper one.
    // Wald's interval of the same fit spans [3.7, 1.6e5]: symmetric in ln, it puts a lower
    // limit far below the one arrest, which no censored run allows.
    std::vector<double> t(8, 100.0);
    std::vector<std::uint8_t> a(8, 0);
    t[0] = 50.0;
    a[0] = 1;
    const LognormalFit fit = fit_lognormal_censored(t, a);
    ASSERT_TRUE(fit.ok());
    const MeanInterval iv = lognormal_mean_profile_interval(t, a, fit);
    EXPECT_FALSE(iv.ok);
    EXPECT_FALSE(iv.bounded_above);
    EXPECT_GT(iv.low, 50.0); // every run lasted at least 50
    EXPECT_LT(iv.low, iv.estimate);
    // Through the options: the same, and a group below min_arrested gets no interval at all.
    MeanIntervalOptions options;
    options.method = MeanIntervalMethod::profile;
    EXPECT_FALSE(lognormal_mean_interval(t, a, fit, options).bounded_above);
    options.method = MeanIntervalMethod::wald;
    EXPECT_TRUE(lognormal_mean_interval(t, a, fit, options).ok);
    options.min_arrested = 2;
    EXPECT_FALSE(lognormal_mean_interval(t, a, fit, options).ok);
}

TEST(Lognormal, MeanProfileIntervalCoversAtTheNominalRateWhereWaldDoesNot) {
    // 1000 samples of n = 8 from LN(ln 1e4, 0.25) censored at the median (half the runs
    // flowing at t_max, as near mu_c). Coverage among the intervals the pipeline uses (a
    // profile without an upper limit is left out of the fit, 2% of samples here). Measured
    // with bench/mean_interval_coverage at 1e4 samples: profile 0.959, Wald 0.901
    // (docs/statistics.md). Bounds: 4 binomial standard errors at 1000 samples (0.0063)
    // below the profile's measured rate, and the profile's ahead of Wald's.
    std::mt19937_64 rng(5);
    std::normal_distribution<double> normal(std::log(1e4), 0.25);
    const double truth = std::exp(std::log(1e4) + 0.5 * 0.0625), horizon = 1e4;
    int profile_covered = 0, profile_bounded = 0, wald_covered = 0, fitted = 0;
    const int samples = 1000;
    for (int k = 0; k < samples; ++k) {
        std::vector<double> t(8);
        std::vector<std::uint8_t> a(8);
        int arrests = 0;
        for (std::size_t i = 0; i < t.size(); ++i) {
            const double v = std::exp(normal(rng));
            a[i] = v < horizon ? 1 : 0;
            t[i] = a[i] ? v : horizon;
            arrests += a[i];
        }
        if (arrests == 0)
            continue;
        const LognormalFit fit = fit_lognormal_censored(t, a);
        if (!fit.ok())
            continue;
        ++fitted;
        const MeanInterval p = lognormal_mean_profile_interval(t, a, fit);
        const MeanInterval w = lognormal_mean_interval(fit);
        profile_bounded += p.ok;
        profile_covered += p.ok && p.low <= truth && truth <= p.high;
        wald_covered += w.ok && w.low <= truth && truth <= w.high;
    }
    const double profile_rate = profile_covered / double(profile_bounded);
    const double wald_rate = wald_covered / double(fitted);
    std::printf("mean interval coverage, n = 8, half censored: profile %.3f, Wald %.3f (%d fits)\n",
                profile_rate, wald_rate, fitted);
    EXPECT_GT(fitted, 0.99 * samples);
    EXPECT_GT(profile_bounded, 0.95 * fitted);
    EXPECT_GT(profile_rate, 0.959 - 4 * 0.0063);
    EXPECT_LT(profile_rate, 0.995);
    EXPECT_GT(profile_rate, wald_rate);
}

TEST(Lognormal, ExtremesGiveAnAnswerOrAClearStatusNeverNaN) {
    auto finite = [](const LognormalFit& f) {
        return std::isfinite(f.m) && std::isfinite(f.s) && std::isfinite(f.se_m) &&
               std::isfinite(f.se_s) && std::isfinite(f.log_likelihood);
    };
    // n = 1 and all equal: s = 0 is degenerate.
    const std::vector<double> one{5.0};
    EXPECT_EQ(fit_lognormal_censored(one).status, FitStatus::degenerate);
    const std::vector<double> equal{3.0, 3.0, 3.0};
    const auto eq = fit_lognormal_censored(equal);
    EXPECT_EQ(eq.status, FitStatus::degenerate);
    EXPECT_TRUE(finite(eq));
    // n = 2 distinct: defined.
    const std::vector<double> two{1.0, 100.0};
    const auto fit2 = fit_lognormal_censored(two);
    ASSERT_TRUE(fit2.ok());
    EXPECT_NEAR(fit2.s, 0.5 * std::log(100.0), 1e-12);
    // Twelve decades.
    std::vector<double> wide;
    for (int k = 0; k <= 12; ++k)
        wide.push_back(std::pow(10.0, k));
    const auto fw = fit_lognormal_censored(wide);
    ASSERT_TRUE(fw.ok());
    EXPECT_TRUE(finite(fw));
    EXPECT_NEAR(fw.m, 6.0 * std::log(10.0), 1e-12);
    // Everything censored: no MLE.
    const std::vector<std::uint8_t> none{0, 0, 0};
    EXPECT_EQ(fit_lognormal_censored(equal, none).status, FitStatus::degenerate);
    // Everything censored but one: finite answer or a clear degenerate status.
    const std::vector<double> t4{2.0, 10.0, 10.0, 10.0};
    const std::vector<std::uint8_t> a4{1, 0, 0, 0};
    const auto f4 = fit_lognormal_censored(t4, a4);
    EXPECT_TRUE(f4.ok() || f4.status == FitStatus::degenerate) << f4.message;
    EXPECT_TRUE(finite(f4));
    EXPECT_FALSE(f4.message.empty());
}

TEST(Lognormal, BadInputNamesTheEntry) {
    const std::vector<double> bad{1.0, -2.0, 3.0};
    const auto f = fit_lognormal_censored(bad);
    EXPECT_EQ(f.status, FitStatus::invalid_input);
    EXPECT_NE(f.message.find("time 2"), std::string::npos) << f.message;
    const std::vector<double> nan{1.0, std::numeric_limits<double>::quiet_NaN()};
    EXPECT_EQ(fit_lognormal_censored(nan).status, FitStatus::invalid_input);
    const std::vector<double> zero{0.0, 1.0};
    EXPECT_EQ(fit_lognormal_censored(zero).status, FitStatus::invalid_input);
    EXPECT_EQ(fit_lognormal_censored(std::vector<double>{}).status, FitStatus::invalid_input);
    const std::vector<std::uint8_t> short_flags{1};
    EXPECT_EQ(fit_lognormal_censored(std::vector<double>{1.0, 2.0}, short_flags).status,
              FitStatus::invalid_input);
}
