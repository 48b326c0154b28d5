#include "support/tsv.hpp"

#include "analysis/bootstrap.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <random>

using namespace flowarrest::analysis;
using flowarrest::testing::data_path;
using flowarrest::testing::read_tsv;

TEST(Bootstrap, IntervalsMatchScipyWithinMonteCarloError) {
    const auto t = read_tsv(data_path("bootstrap_sample.tsv")).column("t");
    const auto ref = read_tsv(data_path("bootstrap_sample.ref.tsv"));
    BootstrapOptions options;
    options.resamples = 20000; // as the reference
    const auto r = bootstrap_mean_and_delta(t, options);
    ASSERT_TRUE(r.ok()) << r.message;
    for (const auto& row : ref.rows) {
        const BootstrapInterval& iv = row[0] == "mean" ? r.mean : r.delta;
        const double low = std::stod(row[2]), high = std::stod(row[3]), se = std::stod(row[4]);
        // An endpoint of B = 20000 resamples has Monte Carlo sd about
        // se sqrt(a(1-a)) / (phi(z_a) sqrt(B)) = 0.019 se (a = 0.025); two independent
        // implementations differ by sqrt(2) of that; z = 6 gives 0.16 se.
        const double tol = 0.16 * se;
        if (row[1] == "BCa") {
            EXPECT_NEAR(iv.bca_low, low, tol) << row[0];
            EXPECT_NEAR(iv.bca_high, high, tol) << row[0];
        } else {
            EXPECT_NEAR(iv.percentile_low, low, tol) << row[0];
            EXPECT_NEAR(iv.percentile_high, high, tol) << row[0];
        }
        // The standard error itself has relative MC sd 1/sqrt(2B) = 0.5%; z = 6 -> 4.2% (x sqrt 2).
        EXPECT_NEAR(iv.standard_error, se, 0.042 * se) << row[0];
    }
}

TEST(Bootstrap, BcaIntervalCoversTheTrueMeanAtAboutTheNominalRate) {
    // Log-normal(0, 0.5): true mean exp(1/8), true Delta sqrt(exp(1/4) - 1).
    std::mt19937_64 rng(5);
    std::lognormal_distribution<double> dist(0.0, 0.5);
    const double true_mean = std::exp(0.125);
    const int trials = 300;
    int covered = 0, covered_pct = 0;
    BootstrapOptions options;
    options.resamples = 2000;
    for (int k = 0; k < trials; ++k) {
        std::vector<double> t(100);
        for (auto& v : t)
            v = dist(rng);
        options.seed = static_cast<std::uint64_t>(k + 1);
        const auto r = bootstrap_mean_and_delta(t, options);
        ASSERT_TRUE(r.ok());
        covered += r.mean.bca_low < true_mean && true_mean < r.mean.bca_high;
        covered_pct += r.mean.percentile_low < true_mean && true_mean < r.mean.percentile_high;
    }
    // Nominal 95%; binomial sd over 300 trials is 1.3%, and bootstrap intervals for a skewed
    // law undercover by a few percent at n = 100. [0.88, 0.99] is z > 5 on the binomial alone.
    EXPECT_GT(covered, 0.88 * trials);
    EXPECT_LT(covered, 0.99 * trials);
    EXPECT_GT(covered_pct, 0.86 * trials);
}

TEST(Bootstrap, SameSeedSameIntervalForAnyThreadCount) {
    const auto t = read_tsv(data_path("bootstrap_sample.tsv")).column("t");
    BootstrapOptions options;
    options.resamples = 5000;
    options.seed = 42;
    omp_set_num_threads(1);
    const auto one = bootstrap_mean_and_delta(t, options);
    omp_set_num_threads(2);
    const auto two = bootstrap_mean_and_delta(t, options);
    omp_set_num_threads(3);
    const auto three = bootstrap_mean_and_delta(t, options);
    EXPECT_EQ(one.mean.bca_low, two.mean.bca_low);
    EXPECT_EQ(one.delta.bca_high, two.delta.bca_high);
    EXPECT_EQ(one.delta.percentile_low, three.delta.percentile_low);
    EXPECT_EQ(one.mean.standard_error, three.mean.standard_error);
    options.seed = 43;
    EXPECT_NE(bootstrap_mean_and_delta(t, options).mean.bca_low, one.mean.bca_low);
}

TEST(Bootstrap, DegenerateSamplesGiveFiniteIntervals) {
    BootstrapOptions options;
    options.resamples = 1000;
    const std::vector<double> one{7.0};
    const auto r1 = bootstrap_mean_and_delta(one, options);
    ASSERT_TRUE(r1.ok());
    EXPECT_EQ(r1.mean.bca_low, 7.0);
    EXPECT_EQ(r1.mean.bca_high, 7.0);
    EXPECT_EQ(r1.delta.estimate, 0.0);
    const std::vector<double> equal(50, 3.0);
    const auto r2 = bootstrap_mean_and_delta(equal, options);
    ASSERT_TRUE(r2.ok());
    EXPECT_EQ(r2.mean.percentile_low, 3.0);
    EXPECT_EQ(r2.delta.bca_high, 0.0);
    std::vector<double> wide;
    for (int k = 0; k <= 12; ++k)
        wide.push_back(std::pow(10.0, k));
    const auto r3 = bootstrap_mean_and_delta(wide, options);
    ASSERT_TRUE(r3.ok());
    EXPECT_TRUE(std::isfinite(r3.delta.bca_low) && std::isfinite(r3.delta.bca_high));
    EXPECT_EQ(bootstrap_mean_and_delta(std::vector<double>{}, options).status,
              FitStatus::invalid_input);
    options.resamples = 1;
    EXPECT_EQ(bootstrap_mean_and_delta(one, options).status, FitStatus::invalid_input);
}

TEST(Bootstrap, QuantileInterpolatesLikeNumpy) {
    const std::vector<double> v{1, 2, 3, 4};
    EXPECT_DOUBLE_EQ(sorted_quantile(v, 0.5), 2.5);
    EXPECT_DOUBLE_EQ(sorted_quantile(v, 0.0), 1.0);
    EXPECT_DOUBLE_EQ(sorted_quantile(v, 1.0), 4.0);
    EXPECT_DOUBLE_EQ(sorted_quantile(v, 0.25), 1.75);
}
