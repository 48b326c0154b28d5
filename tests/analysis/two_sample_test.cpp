// Two-sample KS against scipy.stats.ks_2samp(method="exact") (tests/data/make_reference.py),
// and the properties an exact test must have.
#include "analysis/two_sample.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace {
using flowarrest::analysis::ks_two_sample;

struct Case {
    std::vector<double> a, b;
    double statistic = -1, p_value = -1;
};

std::map<int, Case> read_cases() {
    std::ifstream in(std::string(FLOWARREST_TEST_DATA_DIR) + "/ks_two_sample.tsv");
    std::map<int, Case> cases;
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#')
            continue;
        std::istringstream row(line);
        std::string kind, which, values;
        int k = 0;
        row >> kind >> k;
        if (kind == "sample") {
            row >> which >> values;
            std::vector<double>& v = which == "a" ? cases[k].a : cases[k].b;
            std::istringstream list(values);
            std::string item;
            while (std::getline(list, item, ','))
                v.push_back(std::stod(item));
        } else {
            row >> cases[k].statistic >> cases[k].p_value;
        }
    }
    return cases;
}

TEST(KsTwoSample, MatchesScipyExactForEqualAndShiftedLaws) {
    const auto cases = read_cases();
    ASSERT_EQ(cases.size(), 6u);
    for (const auto& [k, c] : cases) {
        const auto r = ks_two_sample(c.a, c.b);
        ASSERT_TRUE(r.ok()) << r.message;
        // D is a ratio of integers: the same to rounding.
        EXPECT_NEAR(r.statistic, c.statistic, 1e-14) << "case " << k;
        // The p-value is a sum of path probabilities, scipy's a count of paths: they agree to
        // rounding, 1e-9 relative (down to p = 2.6e-14 in case 5).
        EXPECT_NEAR(r.p_value, c.p_value, 1e-9 * c.p_value) << "case " << k;
    }
}

TEST(KsTwoSample, TiesAcrossTheSamplesAreStepsOfBoth) {
    // scipy: ks_2samp([1,2,2,3,4,5], [2,3,3,6,7], method="exact") = (0.4, 0.6883116883116883)
    const std::vector<double> a{1, 2, 2, 3, 4, 5}, b{2, 3, 3, 6, 7};
    const auto r = ks_two_sample(a, b);
    EXPECT_NEAR(r.statistic, 0.4, 1e-15);
    EXPECT_NEAR(r.p_value, 0.6883116883116883, 1e-12);
}

TEST(KsTwoSample, DegenerateAndExtremeSamples) {
    // Identical samples: D = 0, p = 1.
    const std::vector<double> x{3, 1, 2};
    EXPECT_EQ(ks_two_sample(x, x).statistic, 0.0);
    EXPECT_EQ(ks_two_sample(x, x).p_value, 1.0);
    // Completely separated samples of sizes n, m: D = 1, p = 2 / C(n + m, n) (the two
    // orderings that put one sample wholly before the other): 2 / C(7, 3) = 2 / 35.
    const std::vector<double> lo{1, 2, 3}, hi{10, 11, 12, 13};
    const auto r = ks_two_sample(lo, hi);
    EXPECT_EQ(r.statistic, 1.0);
    EXPECT_NEAR(r.p_value, 2.0 / 35.0, 1e-15);
    // One value each, different: D = 1, p = 1 (both orderings reach it).
    EXPECT_NEAR(ks_two_sample(std::vector<double>{1}, std::vector<double>{2}).p_value, 1.0, 1e-15);
    // Empty or non-finite input is refused with a message.
    EXPECT_FALSE(ks_two_sample(std::vector<double>{}, x).ok());
    EXPECT_FALSE(ks_two_sample(std::vector<double>{1, std::nan("")}, x).ok());
}

} // namespace
