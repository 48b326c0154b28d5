#include "common/errors.hpp"

#include "sim/cell.hpp"
#include "sim/random.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

using namespace flowarrest::sim;
using flowarrest::ConfigError;

namespace {
constexpr double kRoundOff = 1e-12; // relative, for O(10) arithmetic on O(10) lengths

Mat3 tilted(double lx, double ly, double lz, double xy, double xz, double yz) {
    Mat3 h;
    h << lx, xy, xz, 0, ly, yz, 0, 0, lz;
    return h;
}

// Shortest image by exhaustive search over |n_k| <= range.
Vec3 brute_minimum_image(const Mat3& h, const Vec3& ds, int range) {
    Vec3 best = h * ds;
    for (int a = -range; a <= range; ++a)
        for (int b = -range; b <= range; ++b)
            for (int c = -range; c <= range; ++c) {
                const Vec3 r = h * (ds - Vec3(a, b, c));
                if (r.squaredNorm() < best.squaredNorm())
                    best = r;
            }
    return best;
}
} // namespace

TEST(Cell, VolumeAndCoordinatesRoundTrip) {
    const Cell cell(tilted(10, 12, 9, 3, -2, 1.5));
    EXPECT_NEAR(cell.volume(), 10.0 * 12.0 * 9.0, kRoundOff * 1080);
    const Vec3 r(1.5, -2.0, 7.25);
    EXPECT_LT((cell.to_real(cell.to_scaled(r)) - r).norm(), kRoundOff * 10);
}

TEST(Cell, PerpendicularWidthOfShearedCellIsLyCosineOfTilt) {
    // xy tilt leaves the x-faces' spacing Lx / sqrt(1 + (xy/Ly)^2) and Ly, Lz unchanged.
    const Cell cell(tilted(10, 10, 10, 6, 0, 0));
    const Vec3 w = cell.perpendicular_widths();
    EXPECT_NEAR(w[0], 10.0 / std::sqrt(1.0 + 0.36), kRoundOff * 10);
    EXPECT_NEAR(w[1], 10.0, kRoundOff * 10);
    EXPECT_NEAR(w[2], 10.0, kRoundOff * 10);
}

TEST(Cell, MinimumImageIsExactWithinHalfTheSmallestWidth) {
    std::mt19937_64 rng(5);
    for (int trial = 0; trial < 200; ++trial) {
        const double t = 0.5 * (2.0 * uniform01(rng) - 1.0);
        Cell cell(tilted(8, 9, 10, 8 * t, -8 * 0.7 * t, 9 * 0.3 * t));
        const double half_width = 0.5 * cell.perpendicular_widths().minCoeff();
        for (int k = 0; k < 50; ++k) {
            const Vec3 si(uniform01(rng), uniform01(rng), uniform01(rng));
            const Vec3 sj(uniform01(rng), uniform01(rng), uniform01(rng));
            const Vec3 brute = brute_minimum_image(cell.h(), si - sj, 2);
            if (brute.norm() >= half_width)
                continue; // rounding promises exactness only here
            EXPECT_LT((cell.minimum_image(si, sj) - brute).norm(), kRoundOff * 10);
        }
    }
}

TEST(Cell, ReductionKeepsTheLatticeAndBoundsEveryTilt) {
    std::mt19937_64 rng(9);
    for (int trial = 0; trial < 500; ++trial) {
        auto big = [&] { return 40.0 * (2.0 * uniform01(rng) - 1.0); };
        const Mat3 h = tilted(5, 6, 7, big(), big(), big());
        Cell cell(h);
        const Mat3i M = cell.reduce();
        // h' = h M with M integer and unimodular: the same lattice of images.
        EXPECT_EQ(M.cast<double>().determinant(), 1.0);
        EXPECT_LT((cell.h() - h * M.cast<double>()).norm(), kRoundOff * h.norm());
        EXPECT_LE(std::abs(cell.h()(0, 1)), 0.5 * 5 * (1 + kRoundOff));
        EXPECT_LE(std::abs(cell.h()(0, 2)), 0.5 * 5 * (1 + kRoundOff));
        EXPECT_LE(std::abs(cell.h()(1, 2)), 0.5 * 6 * (1 + kRoundOff));
        EXPECT_FALSE(cell.needs_reduction());
    }
}

TEST(Cell, NeedsReductionOnlyBeyondTheFlipTilt) {
    EXPECT_FALSE(Cell(tilted(10, 10, 10, 5.9, 0, 0)).needs_reduction());
    EXPECT_TRUE(Cell(tilted(10, 10, 10, 6.1, 0, 0)).needs_reduction());
    EXPECT_TRUE(Cell(tilted(10, 10, 10, 0, -6.1, 0)).needs_reduction());
    EXPECT_TRUE(Cell(tilted(10, 10, 10, 0, 0, 6.1)).needs_reduction());
}

TEST(Cell, InvalidMatricesAreRejectedWithTheEntryNamed) {
    EXPECT_THROW(Cell(tilted(0, 1, 1, 0, 0, 0)), ConfigError);
    EXPECT_THROW(Cell(tilted(1, -1, 1, 0, 0, 0)), ConfigError);
    Mat3 lower = Mat3::Identity();
    lower(2, 0) = 0.1;
    EXPECT_THROW(Cell{lower}, ConfigError);
    Mat3 nan = Mat3::Identity();
    nan(0, 1) = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THROW(Cell{nan}, ConfigError);
    try {
        Cell bad(tilted(1, 1, -2, 0, 0, 0));
        FAIL();
    } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("Lz"), std::string::npos);
        EXPECT_NE(std::string(e.what()).find("-2"), std::string::npos);
    }
}

TEST(Cell, ExponentialIsExactForSimpleShearAndAccurateForCompression) {
    Mat3 shear = Mat3::Zero();
    shear(0, 1) = 0.3;
    const Mat3 e = exp_upper_triangular(shear, 2.0);
    EXPECT_EQ(e(0, 1), 0.6);
    EXPECT_EQ(e(0, 0), 1.0);
    const Mat3 c = exp_upper_triangular(-0.01 * Mat3::Identity(), 0.02);
    // Truncation (0.0002)^5 / 120 is far below round-off.
    EXPECT_NEAR(c(0, 0), std::exp(-0.0002), 1e-16);
}
