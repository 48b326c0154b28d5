// mean_interval_coverage: how often the 95% interval of the censored log-normal's mean covers
// the true mean, Wald (delta method) against profile likelihood, on samples like the
// ensemble's groups: n runs of a log-normal t_c law, censored at a horizon where a fraction
// p of runs has arrested (p = 1: no censoring).
//   mean_interval_coverage [--reps R] [--seed S] [--n "4 8 20"] [--s "0.25 0.5"]
//                          [--p "0.25 0.5 0.75 1"]
// One TSV row per (n, s, p, rule): the fraction of samples with a usable fit (fitted) and
// with an interval under the rule (included), the coverage among the included, and their
// median ln(high/low). Rules: wald, profile (bounded intervals only), each also requiring 2
// arrests; the row profile_unbounded gives the fraction whose profile has no upper limit and
// how often their lower limit alone, [low, inf), covers.
#include "analysis/lognormal.hpp"
#include "bench_cli.hpp"

#include <gsl/gsl_cdf.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace {

std::vector<double> numbers(const std::string& text) {
    std::istringstream in(text);
    std::vector<double> out;
    double v;
    while (in >> v)
        out.push_back(v);
    if (out.empty() || !in.eof())
        throw std::invalid_argument(text);
    return out;
}

// One rule: which interval, and the fewest arrests a sample needs to get one.
struct Rule {
    const char* name;
    bool profile;
    long min_arrested;
};
constexpr Rule kRules[] = {{"wald", false, 1},
                           {"wald_min2", false, 2},
                           {"profile", true, 1},
                           {"profile_min2", true, 2}};
constexpr std::size_t kRuleCount = sizeof(kRules) / sizeof(kRules[0]);

struct Tally {
    long samples = 0, included = 0, covered = 0;
    std::vector<double> width;
};

double median(std::vector<double> v) { // v not empty
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

} // namespace

int main(int argc, char** argv) {
    using namespace flowarrest::analysis;
    long reps = 20000;
    unsigned long seed = 1;
    std::vector<double> ns{4, 8, 20}, ss{0.25, 0.5}, ps{0.25, 0.5, 0.75, 1.0};
    flowarrest::bench::parse_options(
        argc, argv, "mean_interval_coverage",
        "mean_interval_coverage [--reps R] [--seed S] [--n LIST] [--s LIST] [--p LIST]",
        [&](const std::string& name, const auto& value) {
            if (name == "--reps")
                reps = std::stol(value());
            else if (name == "--seed")
                seed = std::stoul(value());
            else if (name == "--n")
                ns = numbers(value());
            else if (name == "--s")
                ss = numbers(value());
            else if (name == "--p")
                ps = numbers(value());
            else
                return false;
            return true;
        });
    std::puts("n\ts\tp_arrest\trule\tsamples\tfitted\tincluded\tcoverage\tmedian_ln_width");
    const double m0 = std::log(1e4);
    for (double nd : ns)
        for (double s0 : ss)
            for (double p : ps) {
                const long n = static_cast<long>(nd);
                const double truth = m0 + 0.5 * s0 * s0; // ln of the law's mean
                const double horizon =
                    p >= 1.0 ? std::numeric_limits<double>::infinity() : std::exp(m0 + s0 * gsl_cdf_ugaussian_Pinv(p));
                std::mt19937_64 rng(seed);
                std::normal_distribution<double> normal(m0, s0);
                Tally tally[kRuleCount];
                long fitted = 0, unbounded = 0, unbounded_covered = 0;
                for (long r = 0; r < reps; ++r) {
                    std::vector<double> t(static_cast<std::size_t>(n));
                    std::vector<std::uint8_t> a(t.size());
                    long k = 0;
                    for (std::size_t i = 0; i < t.size(); ++i) {
                        const double v = std::exp(normal(rng));
                        a[i] = v < horizon ? 1 : 0;
                        t[i] = a[i] ? v : horizon;
                        k += a[i];
                    }
                    for (auto& x : tally)
                        ++x.samples;
                    if (k == 0)
                        continue; // every run censored: no fit, in the ensemble as here
                    const LognormalFit fit = fit_lognormal_censored(t, a);
                    if (!fit.ok())
                        continue;
                    ++fitted;
                    const MeanInterval wald = lognormal_mean_interval(fit);
                    const MeanInterval profile = lognormal_mean_profile_interval(t, a, fit);
                    if (!profile.bounded_above && profile.low > 0.0) {
                        ++unbounded;
                        unbounded_covered += std::log(profile.low) <= truth ? 1 : 0;
                    }
                    for (std::size_t j = 0; j < kRuleCount; ++j) {
                        const MeanInterval& iv = kRules[j].profile ? profile : wald;
                        if (!iv.ok || k < kRules[j].min_arrested)
                            continue;
                        ++tally[j].included;
                        tally[j].covered +=
                            std::log(iv.low) <= truth && truth <= std::log(iv.high) ? 1 : 0;
                        tally[j].width.push_back(std::log(iv.high / iv.low));
                    }
                }
                const auto frac = [](long a, long b) {
                    return static_cast<double>(a) / static_cast<double>(std::max(b, 1L));
                };
                for (std::size_t j = 0; j < kRuleCount; ++j) {
                    char cover[64] = "NA\tNA"; // no sample included under this rule
                    if (tally[j].included > 0)
                        std::snprintf(cover, sizeof cover, "%.4f\t%.3f",
                                      frac(tally[j].covered, tally[j].included),
                                      median(tally[j].width));
                    std::printf("%ld\t%g\t%g\t%s\t%ld\t%.4f\t%.4f\t%s\n", n, s0, p,
                                kRules[j].name, reps, frac(fitted, reps),
                                frac(tally[j].included, reps), cover);
                }
                // NA, not nan, when no sample was unbounded.
                char cover[32] = "NA";
                if (unbounded > 0)
                    std::snprintf(cover, sizeof cover, "%.4f", frac(unbounded_covered, unbounded));
                std::printf("%ld\t%g\t%g\tprofile_unbounded\t%ld\t%.4f\t%.4f\t%s\tinf\n", n, s0,
                            p, reps, frac(fitted, reps), frac(unbounded, reps), cover);
            }
    return 0;
}
