#include "analysis/two_sample.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <vector>

namespace flowarrest::analysis {

namespace {

// Probability that a uniformly random interleaving of n a's and m b's reaches a point with
// |i m - j n| >= d_nm (i a's and j b's taken): the mass that first steps outside, summed, so
// that a tiny p-value keeps its relative precision (1 - P(inside) would not).
double probability_outside(long n, long m, long d_nm) {
    std::vector<double> row(static_cast<std::size_t>(m + 1), 0.0), next(row.size());
    auto outside = [&](long i, long j) { return std::labs(i * m - j * n) >= d_nm; };
    double p_out = 0.0;
    row[0] = 1.0;
    for (long i = 0; i <= n; ++i) {
        std::fill(next.begin(), next.end(), 0.0);
        for (long j = 0; j <= m; ++j) {
            const double p = row[static_cast<std::size_t>(j)];
            if (p == 0.0)
                continue;
            const double left = static_cast<double>((n - i) + (m - j));
            if (left == 0.0)
                continue;
            if (i < n) { // next is an a
                const double q = p * static_cast<double>(n - i) / left;
                if (outside(i + 1, j))
                    p_out += q;
                else
                    next[static_cast<std::size_t>(j)] += q;
            }
            if (j < m) { // next is a b
                const double q = p * static_cast<double>(m - j) / left;
                if (outside(i, j + 1))
                    p_out += q;
                else
                    row[static_cast<std::size_t>(j + 1)] += q;
            }
        }
        row.swap(next);
    }
    return std::min(1.0, p_out);
}

} // namespace

KsResult ks_two_sample(std::span<const double> a, std::span<const double> b) {
    KsResult r;
    r.n_a = static_cast<long>(a.size());
    r.n_b = static_cast<long>(b.size());
    if (a.empty() || b.empty()) {
        r.message = "each sample needs at least one value";
        return r;
    }
    auto finite = [](double v) { return std::isfinite(v); };
    if (!std::all_of(a.begin(), a.end(), finite) || !std::all_of(b.begin(), b.end(), finite)) {
        r.message = "a sample holds a value that is not finite";
        return r;
    }
    std::vector<double> x(a.begin(), a.end()), y(b.begin(), b.end());
    std::sort(x.begin(), x.end());
    std::sort(y.begin(), y.end());
    const long n = r.n_a, m = r.n_b;
    // D in units of 1/(n m): |i m - j n| at the steps of the two empirical functions, taking
    // every copy of a tied value before comparing.
    long i = 0, j = 0, d_nm = 0;
    while (i < n || j < m) {
        const double v = (j >= m || (i < n && x[static_cast<std::size_t>(i)] <= y[static_cast<std::size_t>(j)]))
                             ? x[static_cast<std::size_t>(i)]
                             : y[static_cast<std::size_t>(j)];
        while (i < n && x[static_cast<std::size_t>(i)] == v)
            ++i;
        while (j < m && y[static_cast<std::size_t>(j)] == v)
            ++j;
        d_nm = std::max(d_nm, std::labs(i * m - j * n));
    }
    r.statistic = static_cast<double>(d_nm) / (static_cast<double>(n) * static_cast<double>(m));
    r.p_value = d_nm == 0 ? 1.0 : probability_outside(n, m, d_nm);
    r.status = FitStatus::ok;
    return r;
}

} // namespace flowarrest::analysis
