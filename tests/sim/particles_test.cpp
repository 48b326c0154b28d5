#include "sim/particles.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace flowarrest::sim;

TEST(Particles, DiametersAreUniformInTheGivenRangeAndMeanMassIsOne) {
    const long n = 100000;
    const Particles p = make_polydisperse({n, 0.1, 1.0}, 42);
    double mass_sum = 0.0, mass_sq = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        ASSERT_GE(2.0 * p.radius[i], 0.9);
        ASSERT_LT(2.0 * p.radius[i], 1.1);
        mass_sum += p.mass[i];
        mass_sq += p.mass[i] * p.mass[i];
        // Solid sphere: I = m D^2 / 10.
        ASSERT_NEAR(1.0 / p.inv_inertia[i], p.mass[i] * 4.0 * p.radius[i] * p.radius[i] / 10.0,
                    1e-15);
    }
    const double mean = mass_sum / n;
    const double standard_error = std::sqrt((mass_sq / n - mean * mean) / n);
    // The distribution mean is 1 by construction; z = 6 on the sample mean.
    EXPECT_NEAR(mean, 1.0, 6.0 * standard_error);
}

TEST(Particles, MeanCubedDiameterMatchesMethodValue) {
    EXPECT_NEAR(mean_cubed_diameter(0.1), 1.01, 1e-14); // docs/method.md section 2
    EXPECT_EQ(mean_cubed_diameter(0.0), 1.0);
}

TEST(Particles, MonodisperseHasUnitMassAndDiameter) {
    const Particles p = make_polydisperse({10, 0.0, 1.0}, 1);
    for (std::size_t i = 0; i < p.size(); ++i) {
        EXPECT_EQ(p.radius[i], 0.5);
        EXPECT_NEAR(p.mass[i], 1.0, 1e-15);
    }
}

TEST(Particles, SameSeedSameDiameters) {
    const Particles a = make_polydisperse({1000, 0.1, 1.0}, 5);
    const Particles b = make_polydisperse({1000, 0.1, 1.0}, 5);
    const Particles c = make_polydisperse({1000, 0.1, 1.0}, 6);
    EXPECT_EQ(a.radius, b.radius);
    EXPECT_NE(a.radius, c.radius);
}

TEST(Particles, ValidateNamesBadCountAndPolydispersity) {
    EXPECT_EQ(PolydispersityParams({0, 0.1, 1.0}).validate().size(), 1u);
    EXPECT_NE(PolydispersityParams({-5, 0.1, 1.0}).validate()[0].find("N"), std::string::npos);
    EXPECT_NE(PolydispersityParams({10, 1.0, 1.0}).validate()[0].find("polydispersity"),
              std::string::npos);
    EXPECT_EQ(PolydispersityParams({10, -0.1, 1.0}).validate().size(), 1u);
    EXPECT_TRUE(PolydispersityParams({10, 0.0, 1.0}).validate().empty());
}
