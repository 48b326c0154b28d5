#include "analysis/bootstrap.hpp"

#include "analysis/gsl_support.hpp"
#include "analysis/lognormal.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace flowarrest::analysis {

namespace {

std::uint64_t splitmix64(std::uint64_t& state) {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

// xoshiro256** (Blackman and Vigna): fast, 256-bit state, cheap to seed per resample.
class Xoshiro256 {
  public:
    Xoshiro256(std::uint64_t seed, std::uint64_t stream) {
        std::uint64_t sm = seed ^ (stream * 0xd1342543de82ef95ULL);
        for (auto& w : s_)
            w = splitmix64(sm);
    }
    std::uint64_t next() {
        const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
        const std::uint64_t t = s_[1] << 17;
        s_[2] ^= s_[0];
        s_[3] ^= s_[1];
        s_[1] ^= s_[2];
        s_[0] ^= s_[3];
        s_[2] ^= t;
        s_[3] = rotl(s_[3], 45);
        return result;
    }
    // Uniform integer in [0, n), unbiased (Lemire 2019, multiply and reject).
    std::uint64_t below(std::uint64_t n) {
        unsigned __int128 m = static_cast<unsigned __int128>(next()) * n;
        auto low = static_cast<std::uint64_t>(m);
        if (low < n) {
            const std::uint64_t threshold = (0 - n) % n;
            while (low < threshold) {
                m = static_cast<unsigned __int128>(next()) * n;
                low = static_cast<std::uint64_t>(m);
            }
        }
        return static_cast<std::uint64_t>(m >> 64);
    }

  private:
    static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
    std::uint64_t s_[4];
};

// Statistic from sums of deviations d = t - shift (shifting keeps the variance accurate when
// the times span many decades).
double mean_of(double shift, double sum_d, double n) { return shift + sum_d / n; }
double delta_of(double shift, double sum_d, double sum_d2, double n) {
    const double mean_d = sum_d / n;
    const double variance = std::max(0.0, sum_d2 / n - mean_d * mean_d);
    return std::sqrt(variance) / (shift + mean_d);
}

BootstrapInterval summarise(std::vector<double>& resampled, double estimate,
                            const std::vector<double>& jackknife, double confidence) {
    BootstrapInterval out;
    out.estimate = estimate;
    const auto b = static_cast<double>(resampled.size());
    double mean = 0.0;
    for (double v : resampled)
        mean += v;
    mean /= b;
    double ss = 0.0;
    long below = 0, below_or_equal = 0;
    for (double v : resampled) {
        ss += (v - mean) * (v - mean);
        below += v < estimate;
        below_or_equal += v <= estimate;
    }
    out.standard_error = resampled.size() > 1 ? std::sqrt(ss / (b - 1.0)) : 0.0;
    std::sort(resampled.begin(), resampled.end());
    const double alpha = 0.5 * (1.0 - confidence);
    out.percentile_low = sorted_quantile(resampled, alpha);
    out.percentile_high = sorted_quantile(resampled, 1.0 - alpha);

    // BCa (Efron 1987), with the tie convention of scipy.stats.bootstrap.
    const double fraction = 0.5 * static_cast<double>(below + below_or_equal) / b;
    const double fraction_clamped = std::clamp(fraction, 0.5 / b, 1.0 - 0.5 / b);
    out.bias_correction = detail::normal_quantile(fraction_clamped);
    double jack_mean = 0.0;
    for (double v : jackknife)
        jack_mean += v;
    jack_mean /= std::max<double>(1.0, static_cast<double>(jackknife.size()));
    double num = 0.0, den = 0.0;
    for (double v : jackknife) {
        const double d = jack_mean - v;
        num += d * d * d;
        den += d * d;
    }
    out.acceleration = den > 0.0 ? num / (6.0 * std::pow(den, 1.5)) : 0.0;
    auto adjusted = [&](double z_alpha) {
        const double z0 = out.bias_correction;
        return detail::normal_cdf(z0 + (z0 + z_alpha) / (1.0 - out.acceleration * (z0 + z_alpha)));
    };
    out.bca_low = sorted_quantile(resampled, adjusted(detail::normal_quantile(alpha)));
    out.bca_high = sorted_quantile(resampled, adjusted(detail::normal_quantile(1.0 - alpha)));
    return out;
}

} // namespace

double sorted_quantile(std::span<const double> sorted, double q) {
    if (sorted.empty())
        return 0.0;
    const double position = std::clamp(q, 0.0, 1.0) * static_cast<double>(sorted.size() - 1);
    const auto lo = static_cast<std::size_t>(std::floor(position));
    const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
    const double w = position - static_cast<double>(lo);
    return sorted[lo] + w * (sorted[hi] - sorted[lo]);
}

BootstrapResult bootstrap_mean_and_delta(std::span<const double> t,
                                         const BootstrapOptions& options) {
    detail::init_gsl();
    BootstrapResult result;
    result.message = check_sample(t, {});
    if (!result.message.empty())
        return result;
    if (options.resamples < 2) {
        result.message = "resamples must be >= 2 (got " + std::to_string(options.resamples) + ")";
        return result;
    }
    if (!(options.confidence > 0.0 && options.confidence < 1.0)) {
        result.message = "confidence must be in (0, 1)";
        return result;
    }
    const std::size_t n = t.size();
    const double nd = static_cast<double>(n);
    result.n = static_cast<long>(n);
    result.resamples = options.resamples;

    double shift = 0.0;
    for (double v : t)
        shift += v;
    shift /= nd;
    std::vector<double> d(n);
    double sum_d = 0.0, sum_d2 = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        d[i] = t[i] - shift;
        sum_d += d[i];
        sum_d2 += d[i] * d[i];
    }
    const double mean_hat = mean_of(shift, sum_d, nd);
    const double delta_hat = delta_of(shift, sum_d, sum_d2, nd);

    const auto b_count = static_cast<std::size_t>(options.resamples);
    std::vector<double> means(b_count), deltas(b_count);
#pragma omp parallel for schedule(static)
    for (std::int64_t bb = 0; bb < static_cast<std::int64_t>(b_count); ++bb) {
        Xoshiro256 rng(options.seed, static_cast<std::uint64_t>(bb));
        double s1 = 0.0, s2 = 0.0;
        for (std::size_t k = 0; k < n; ++k) {
            const double v = d[rng.below(n)];
            s1 += v;
            s2 += v * v;
        }
        means[static_cast<std::size_t>(bb)] = mean_of(shift, s1, nd);
        deltas[static_cast<std::size_t>(bb)] = delta_of(shift, s1, s2, nd);
    }

    // Jackknife (leave one out) for the acceleration.
    std::vector<double> jack_mean, jack_delta;
    if (n > 1) {
        jack_mean.resize(n);
        jack_delta.resize(n);
        for (std::size_t i = 0; i < n; ++i) {
            jack_mean[i] = mean_of(shift, sum_d - d[i], nd - 1.0);
            jack_delta[i] = delta_of(shift, sum_d - d[i], sum_d2 - d[i] * d[i], nd - 1.0);
        }
    }
    result.mean = summarise(means, mean_hat, jack_mean, options.confidence);
    result.delta = summarise(deltas, delta_hat, jack_delta, options.confidence);
    result.status = FitStatus::ok;
    result.message = n == 1 ? "a single time: every resample equals it" : "";
    return result;
}

} // namespace flowarrest::analysis
