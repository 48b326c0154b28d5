#include "support/tsv.hpp"

#include "analysis/model_comparison.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace flowarrest::analysis;
using flowarrest::testing::data_path;
using flowarrest::testing::read_tsv;

namespace {
double rel(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }
// The reference maximises each likelihood with Nelder-Mead (xatol 1e-13 in log parameters):
// parameters agree to ~1e-7, log-likelihoods (flat at the optimum) far better.
constexpr double kParamTol = 1e-6;
constexpr double kLogLikTol = 1e-9;
} // namespace

TEST(ModelComparison, FitsAndRatiosMatchScipyForTwoXmin) {
    const auto data = read_tsv(data_path("comparison_sample.tsv"));
    const auto ref = read_tsv(data_path("comparison_sample.ref.tsv"));
    const auto t = data.column("t");
    std::vector<std::uint8_t> a;
    for (double v : data.column("arrested"))
        a.push_back(v != 0.0);
    for (const char* rule : {"min", "q20"}) {
        double x_min = 0.0;
        for (const auto& row : ref.rows)
            if (row[0] == rule)
                x_min = std::stod(row[1]);
        const auto c = compare_heavy_tailed(t, a, std::string(rule) == "min" ? 0.0 : x_min);
        ASSERT_TRUE(c.ok()) << c.message;
        EXPECT_EQ(c.x_min, x_min);
        for (const auto& row : ref.rows) {
            if (row[0] != rule)
                continue;
            const ModelFit* fit = nullptr;
            for (const auto& f : c.fits)
                if (f.name == row[2])
                    fit = &f;
            ASSERT_NE(fit, nullptr) << row[2];
            ASSERT_TRUE(fit->ok()) << row[2] << ": " << fit->message;
            EXPECT_LT(rel(fit->params[0], std::stod(row[3])), kParamTol) << rule << " " << row[2];
            if (fit->params.size() > 1) {
                EXPECT_LT(rel(fit->params[1], std::stod(row[4])), kParamTol)
                    << rule << " " << row[2];
            }
            EXPECT_LT(rel(fit->log_likelihood, std::stod(row[5])), kLogLikTol)
                << rule << " " << row[2];
            if (row[2] == "lognormal")
                continue;
            const LikelihoodRatio* r = nullptr;
            for (const auto& q : c.ratios)
                if (q.alternative == row[2])
                    r = &q;
            ASSERT_NE(r, nullptr);
            // R is a difference of log-likelihoods of ~1e3: absolute 1e-5.
            EXPECT_NEAR(r->ratio, std::stod(row[6]), 1e-5) << rule << " " << row[2];
            EXPECT_LT(rel(r->p_value, std::stod(row[7])), 1e-4) << rule << " " << row[2];
        }
    }
}

TEST(ModelComparison, LognormalDataFavourLognormalOverPowerLaw) {
    std::mt19937_64 rng(2);
    std::lognormal_distribution<double> dist(3.0, 0.6);
    std::vector<double> t(2000);
    for (auto& v : t)
        v = dist(rng);
    const auto c = compare_heavy_tailed(t);
    ASSERT_TRUE(c.ok());
    for (const auto& r : c.ratios) {
        EXPECT_GT(r.ratio, 0.0) << r.alternative;
        EXPECT_LT(r.p_value, 1e-3) << r.alternative; // 2000 points decide clearly
    }
}

TEST(ModelComparison, DegenerateInputIsReported) {
    const std::vector<double> one{3.0};
    EXPECT_EQ(compare_heavy_tailed(one).status, FitStatus::degenerate);
    const std::vector<double> bad{1.0, 0.0};
    EXPECT_EQ(compare_heavy_tailed(bad).status, FitStatus::invalid_input);
    const std::vector<double> t{1, 2, 3};
    const std::vector<std::uint8_t> none{0, 0, 0};
    EXPECT_EQ(compare_heavy_tailed(t, none).status, FitStatus::degenerate);
}
