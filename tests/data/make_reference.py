#!/usr/bin/python3
"""Independent reference values for tests/analysis, computed once with Debian's scipy.

Run with the system python (Debian's python3-scipy; a pyenv python earlier on PATH lacks it):
    /usr/bin/python3 tests/data/make_reference.py tests/data
Writes, for each case: <case>.tsv (columns t, arrested) and <case>.ref.tsv (expected values).
"""
import sys, os
import numpy as np
from scipy import stats, optimize, special

out = sys.argv[1] if len(sys.argv) > 1 else "."
rng = np.random.default_rng(20261213)


def write(name, header, rows):
    with open(os.path.join(out, name), "w") as f:
        f.write("\t".join(header) + "\n")
        for r in rows:
            f.write("\t".join(repr(float(v)) if isinstance(v, float) else str(v) for v in r) + "\n")


def censored_lognormal_mle(t, arrested):
    y = np.log(t)
    ev = arrested == 1

    def nll(p):
        m, log_s = p
        s = np.exp(log_s)
        ll = np.sum(stats.norm.logpdf(y[ev], m, s) - y[ev]) + np.sum(stats.norm.logsf(y[~ev], m, s))
        return -ll

    start = [y[ev].mean(), np.log(y[ev].std() + 1e-3)]
    r = optimize.minimize(nll, start, method="Nelder-Mead",
                          options={"xatol": 1e-12, "fatol": 1e-14, "maxiter": 20000, "maxfev": 40000})
    r = optimize.minimize(nll, r.x, method="BFGS", options={"gtol": 1e-11})
    return r.x[0], float(np.exp(r.x[1])), -r.fun


# Censored log-normal samples: (name, n, m, s, censoring time quantile or fixed t_max)
cases = [
    ("lognormal_half_censored", 200, 6.0, 1.2, 0.5),
    ("lognormal_mostly_censored", 30, 3.0, 0.8, 0.2),
    ("lognormal_light_censoring", 1000, 9.0, 2.5, 0.95),
]
for name, n, m, s, q in cases:
    t = rng.lognormal(m, s, n)
    t_max = float(np.quantile(t, q))
    arrested = (t <= t_max).astype(int)
    t_obs = np.where(arrested == 1, t, t_max)
    write(name + ".tsv", ["t", "arrested"], zip(map(float, t_obs), arrested))
    m_hat, s_hat, ll = censored_lognormal_mle(t_obs, arrested)
    write(name + ".ref.tsv", ["m", "s", "log_likelihood"], [(float(m_hat), float(s_hat), float(ll))])

# Bootstrap reference: scipy.stats.bootstrap, BCa and percentile, for the mean and Delta.
t = rng.lognormal(5.0, 1.0, 200)
write("bootstrap_sample.tsv", ["t"], [(float(v),) for v in t])


def delta(x, axis=-1):
    return np.std(x, axis=axis) / np.mean(x, axis=axis)


rows = []
for stat_name, fn in (("mean", np.mean), ("delta", delta)):
    for method in ("percentile", "BCa"):
        res = stats.bootstrap((t,), fn, n_resamples=20000, method=method, confidence_level=0.95,
                              vectorized=True, random_state=np.random.default_rng(7))
        rows.append((stat_name, method, float(res.confidence_interval.low),
                     float(res.confidence_interval.high), float(res.standard_error)))
write("bootstrap_sample.ref.tsv", ["statistic", "method", "low", "high", "standard_error"], rows)

# Divergence fit reference: scipy.optimize.least_squares on synthetic points of
# tbar = t0 + A (mu_c - mu)^-alpha with 5% multiplicative noise and 95% intervals.
mu = np.array([0.30, 0.315, 0.325, 0.333, 0.339, 0.343, 0.346, 0.348])
mu_c, alpha, t0, A = 0.35, 1.3, 500.0, 2.0
clean = t0 + A * (mu_c - mu) ** (-alpha)
tbar = clean * np.exp(rng.normal(0.0, 0.05, mu.size))
half = 1.96 * 0.05
lo, hi = tbar * np.exp(-half), tbar * np.exp(half)
write("divergence_points.tsv", ["mu", "tbar", "tbar_lo", "tbar_hi"],
      [tuple(map(float, r)) for r in zip(mu, tbar, lo, hi)])
z = stats.norm.ppf(0.975)
rows = []
for mode in ("relative", "linear"):
    sig = (np.log(hi) - np.log(lo)) / (2 * z) if mode == "relative" else (hi - lo) / (2 * z)

    def res(p):
        mc, al, la, t = p
        f = t + np.exp(la) * (mc - mu) ** (-al)
        return (np.log(f) - np.log(tbar)) / sig if mode == "relative" else (f - tbar) / sig

    r = optimize.least_squares(res, [0.3505, 1.2, np.log(2.5), 400.0], method="trf",
                               bounds=([mu.max() + 1e-9, 1e-8, -700, 0.0], [1.0, 20.0, 700, tbar.min()]),
                               xtol=1e-15, ftol=1e-15, gtol=1e-15, max_nfev=100000)
    # Polish with MINPACK's Levenberg-Marquardt (unbounded; the optimum is interior).
    r = optimize.least_squares(res, r.x, method="lm", xtol=1e-15, ftol=1e-15, gtol=1e-15,
                               max_nfev=100000)
    rows.append((mode, float(r.x[0]), float(r.x[1]), float(r.x[3]), float(np.exp(r.x[2])),
                 float(2 * r.cost)))
write("divergence_points.ref.tsv", ["residuals", "mu_c", "alpha", "t0", "A", "chi2"], rows)

# Profile-likelihood interval of mu_c on the same points (relative residuals): chi^2
# minimised over (alpha, ln A, t0) with mu_c held, and the two mu_c where it rises z^2 above
# its minimum, by Brent's method.
sig = (np.log(hi) - np.log(lo)) / (2 * z)
best = rows[0]


def profile(mc, start):
    def res(p):
        al, la, t = p
        return (np.log(t + np.exp(la) * (mc - mu) ** (-al)) - np.log(tbar)) / sig
    r = optimize.least_squares(res, start, method="trf",
                               bounds=([1e-8, -700, 0.0], [20.0, 700, tbar.min()]),
                               xtol=1e-15, ftol=1e-15, gtol=1e-15, max_nfev=100000)
    return 2 * r.cost


start = [best[2], np.log(best[4]), best[3]]
chi2_min = best[5]
excess = lambda mc: profile(mc, start) - chi2_min - z * z
low = optimize.brentq(excess, mu.max() + 1e-9, best[1], xtol=1e-14)
high = optimize.brentq(excess, best[1], best[1] + 0.5, xtol=1e-14)
write("divergence_profile.ref.tsv", ["residuals", "delta_chi2", "low", "high"],
      [("relative", float(z * z), float(low), float(high))])

# Model comparison reference: each law fitted by scipy on t >= x_min, truncated at x_min,
# censored through logsf; Vuong's ratio from the pointwise log-likelihoods.
t = rng.lognormal(4.0, 1.0, 300)
t_max = float(np.quantile(t, 0.9))
arrested = (t <= t_max).astype(int)
t_obs = np.where(arrested == 1, t, t_max)
write("comparison_sample.tsv", ["t", "arrested"], zip(map(float, t_obs), arrested))


def fit_truncated(dist_logpdf, dist_logsf, start, x, ev, xmin):
    def pointwise(p):
        return np.where(ev, dist_logpdf(x, p), dist_logsf(x, p)) - dist_logsf(np.array([xmin]), p)[0]

    def nll(p):
        v = -np.sum(pointwise(p))
        return v if np.isfinite(v) else 1e300

    r = optimize.minimize(nll, start, method="Nelder-Mead",
                          options={"xatol": 1e-12, "fatol": 1e-13, "maxiter": 40000, "maxfev": 80000})
    r = optimize.minimize(nll, r.x, method="Nelder-Mead",
                          options={"xatol": 1e-13, "fatol": 1e-14, "maxiter": 40000, "maxfev": 80000})
    return r.x, pointwise(r.x)


rows = []
for label, xmin in (("min", float(t_obs.min())), ("q20", float(np.quantile(t_obs, 0.2)))):
    keep = t_obs >= xmin
    x, ev = t_obs[keep], arrested[keep] == 1
    ln_p, ln_pw = fit_truncated(lambda x, p: stats.lognorm.logpdf(x, np.exp(p[1]), scale=np.exp(p[0])),
                                lambda x, p: stats.lognorm.logsf(x, np.exp(p[1]), scale=np.exp(p[0])),
                                [np.log(x).mean(), np.log(np.log(x).std())], x, ev, xmin)
    ex_p, ex_pw = fit_truncated(lambda x, p: stats.expon.logpdf(x, scale=np.exp(-p[0])),
                                lambda x, p: stats.expon.logsf(x, scale=np.exp(-p[0])),
                                [-np.log(x.mean())], x, ev, xmin)
    pl_p, pl_pw = fit_truncated(lambda x, p: stats.pareto.logpdf(x, np.exp(p[0]), scale=xmin),
                                lambda x, p: stats.pareto.logsf(x, np.exp(p[0]), scale=xmin),
                                [0.0], x, ev, xmin)
    we_p, we_pw = fit_truncated(lambda x, p: stats.weibull_min.logpdf(x, np.exp(p[0]), scale=np.exp(p[1])),
                                lambda x, p: stats.weibull_min.logsf(x, np.exp(p[0]), scale=np.exp(p[1])),
                                [0.0, np.log(x.mean())], x, ev, xmin)
    n = x.size
    for name, params, pw in (("lognormal", (ln_p[0], np.exp(ln_p[1])), ln_pw),
                             ("exponential", (np.exp(ex_p[0]),), ex_pw),
                             ("power_law", (1.0 + np.exp(pl_p[0]),), pl_pw),
                             ("stretched_exponential", (np.exp(we_p[0]), np.exp(we_p[1])), we_pw)):
        diff = ln_pw - pw
        R = float(diff.sum())
        sigma = float(diff.std())
        p_value = float(special.erfc(abs(R) / np.sqrt(2 * n * sigma ** 2))) if sigma > 0 else 1.0
        rows.append((label, xmin, name, float(params[0]), float(params[1]) if len(params) > 1 else 0.0,
                     float(pw.sum()), R, p_value))
write("comparison_sample.ref.tsv",
      ["x_min_rule", "x_min", "law", "p0", "p1", "log_likelihood", "ratio", "p_value"], rows)

# Two-sample Kolmogorov-Smirnov (analysis/two_sample): exact p-values of scipy's ks_2samp for
# log-normal samples of several sizes, equal and shifted laws. One line per sample
# ("sample", case, a|b, comma-separated values) and per expectation ("expect", case, D, p).
ks_rng = np.random.default_rng(5)
with open(os.path.join(out, "ks_two_sample.tsv"), "w") as f:
    f.write("# two-sample KS references: scipy %s stats.ks_2samp(method='exact'); rows: case, "
            "sample (a|b), values (comma-separated); then case, statistic, p_value\n"
            % __import__("scipy").__version__)
    for k, (n, m, shift) in enumerate([(5, 7, 0.0), (24, 24, 0.3), (20, 30, 1.0), (100, 80, 0.2),
                                       (12, 24, 0.0), (200, 200, 0.5)]):
        a = ks_rng.lognormal(8, 0.5, n)
        b = ks_rng.lognormal(8 + shift, 0.5, m)
        r = stats.ks_2samp(a, b, method="exact")
        f.write("sample\t%d\ta\t%s\n" % (k, ",".join(repr(float(v)) for v in a)))
        f.write("sample\t%d\tb\t%s\n" % (k, ",".join(repr(float(v)) for v in b)))
        f.write("expect\t%d\t%r\t%r\n" % (k, float(r.statistic), float(r.pvalue)))

# The divergence fit with mu_c held (postprocess powerlaw --fix-mu-c) on the same points:
# (alpha, ln A, t0) by least squares at mu_c = 0.352 and 0.36, both residual modes, and
# alpha's standard error from (J^T J)^-1 (absolute: the weights are the intervals'; with t0
# on its bound, as at 0.36, the errors of the free coordinates are not comparable and the
# test leaves them out).
rows = []
for held in (0.352, 0.36):
    for mode in ("relative", "linear"):
        sig = (np.log(hi) - np.log(lo)) / (2 * z) if mode == "relative" else (hi - lo) / (2 * z)

        def res(p):
            al, la, t = p
            f = t + np.exp(la) * (held - mu) ** (-al)
            return (np.log(f) - np.log(tbar)) / sig if mode == "relative" else (f - tbar) / sig

        # Bounded (trf only): at 0.36 the optimum lies on t0 = min(tbar), our bound too.
        r = optimize.least_squares(res, [1.2, np.log(2.5), 400.0], method="trf",
                                   bounds=([1e-8, -700, 0.0], [20.0, 700, tbar.min()]),
                                   xtol=1e-15, ftol=1e-15, gtol=1e-15, max_nfev=100000)
        cov = np.linalg.inv(r.jac.T @ r.jac)
        rows.append((held, mode, float(r.x[0]), float(r.x[2]), float(np.exp(r.x[1])),
                     float(2 * r.cost), float(np.sqrt(cov[0, 0]))))
write("divergence_held.ref.tsv", ["mu_c", "residuals", "alpha", "t0", "A", "chi2", "se_alpha"], rows)

# Profile-likelihood interval of the censored log-normal's mean, theta = ln(e^(m + s^2/2)):
# the thetas where 2 [l_max - max_s l(theta - s^2/2, s)] = chi2_1(0.95), by bounded scalar
# minimisation over ln s and brentq on theta (no rng: the cases are read back or fixed).
# The upper limit is searched to 1e3 times the estimate, as postprocess does; past it: inf.
def mean_profile_interval(t, arrested, level=0.95, reach=np.log(1e3)):
    y = np.log(t)
    ev = arrested == 1

    def ll(m, s):
        return np.sum(stats.norm.logpdf(y[ev], m, s) - y[ev]) + np.sum(stats.norm.logsf(y[~ev], m, s))

    m_hat, s_hat, l_hat = censored_lognormal_mle(t, arrested)
    theta_hat = m_hat + 0.5 * s_hat ** 2

    def profile(theta):
        top = max(np.log(s_hat) + 3, 0.5 * np.log(2 * abs(theta - theta_hat) + s_hat ** 2) + 2)
        grid = np.linspace(np.log(s_hat) - 6, top, 400)
        vals = [ll(theta - 0.5 * np.exp(2 * u), np.exp(u)) for u in grid]
        k = int(np.argmax(vals))
        lo, hi = grid[max(k - 1, 0)], grid[min(k + 1, len(grid) - 1)]
        r = optimize.minimize_scalar(lambda u: -ll(theta - 0.5 * np.exp(2 * u), np.exp(u)),
                                     bounds=(lo, hi), method="bounded", options={"xatol": 1e-12})
        return max(-r.fun, vals[k])

    q = stats.chi2.ppf(level, 1)
    g = lambda th: 2 * (l_hat - profile(th)) - q
    limits = []
    for sign in (-1, 1):
        edge = theta_hat + sign * reach
        if g(edge) < 0:
            limits.append(np.inf)
            continue
        limits.append(optimize.brentq(g, theta_hat, edge, xtol=1e-13, rtol=1e-13))
    return np.exp(theta_hat), np.exp(limits[0]), np.exp(limits[1])


rows = []
profile_cases = [(name, None, None) for name, *_ in cases] + [
    # one arrest just before the horizon, three censored at it (campaign seeds 101, b's group)
    ("one_arrest", np.array([58300.0, 6e4, 6e4, 6e4]), np.array([1, 0, 0, 0])),
    # five uncensored times
    ("uncensored_five", np.array([3.0, 5.0, 8.0, 13.0, 21.0]), np.array([1, 1, 1, 1, 1])),
]
for name, t, arrested in profile_cases:
    inline = t is not None  # otherwise the data are <name>.tsv: t and arrested say "file"
    if not inline:
        data = np.loadtxt(os.path.join(out, name + ".tsv"), skiprows=1)
        t, arrested = data[:, 0], data[:, 1].astype(int)
    est, low, high = mean_profile_interval(t, arrested)
    rows.append((name, ",".join(repr(float(v)) for v in t) if inline else "file",
                 ",".join(str(int(a)) for a in arrested) if inline else "file",
                 float(est), float(low), float(high)))
write("lognormal_mean_profile.ref.tsv", ["case", "t", "arrested", "mean", "low", "high"], rows)

# The divergence fit with side errors (postprocess powerlaw --side-errors) on the same points
# with asymmetric intervals, lo = tbar e^(-w), hi = tbar e^(3 w) with the points' own w: the
# residual is weighed by (ln hi - ln tbar)/z where the model lies above the point, by
# (ln tbar - ln lo)/z below. scipy's bounded trf from the symmetric optimum, then MINPACK lm.
d = np.loadtxt(os.path.join(out, "divergence_points.tsv"), skiprows=1)
mu_s, tbar_s = d[:, 0], d[:, 1]
w = (np.log(d[:, 3]) - np.log(d[:, 1]))
lo_a, hi_a = tbar_s * np.exp(-w), tbar_s * np.exp(3 * w)
sig_below, sig_above = np.log(tbar_s / lo_a) / z, np.log(hi_a / tbar_s) / z


def res_side(p):
    mc, al, la, t = p
    f = t + np.exp(la) * (mc - mu_s) ** (-al)
    r = np.log(f) - np.log(tbar_s)
    return r / np.where(r > 0, sig_above, sig_below)


r = optimize.least_squares(res_side, [0.3505, 1.2, np.log(2.5), 400.0], method="trf",
                           bounds=([mu_s.max() + 1e-9, 1e-8, -700, 0.0], [1.0, 20.0, 700, tbar_s.min()]),
                           xtol=1e-15, ftol=1e-15, gtol=1e-15, max_nfev=100000)
r = optimize.least_squares(res_side, r.x, method="lm", xtol=1e-15, ftol=1e-15, gtol=1e-15,
                           max_nfev=100000)
write("divergence_side_errors.tsv", ["mu", "tbar", "tbar_lo", "tbar_hi"],
      [tuple(map(float, v)) for v in zip(mu_s, tbar_s, lo_a, hi_a)])
write("divergence_side_errors.ref.tsv", ["mu_c", "alpha", "t0", "A", "chi2"],
      [(float(r.x[0]), float(r.x[1]), float(r.x[3]), float(np.exp(r.x[2])), float(2 * r.cost))])


# Logistic boundary (analysis/boundary.hpp): P(y = 1 | x) = 1 / (1 + exp((x - x50) / w)) by
# maximum likelihood on (x50, ln w), and the 95% profile-likelihood limits of x50 and w (the
# other parameter re-fitted), scipy's minimisers and brentq. Its own generator, so the cases
# above do not move.
rng_b = np.random.default_rng(20261223)
x_b = np.repeat(np.arange(0.30, 0.401, 0.02), 8)
y_b = (rng_b.random(x_b.size) < 1 / (1 + np.exp((x_b - 0.355) / 0.012))).astype(int)


def nll_b(x50, log_w):
    z = (x_b - x50) / np.exp(log_w)
    return float(np.sum(np.logaddexp(0.0, z) - (1 - y_b) * z))


fit_b = optimize.minimize(lambda p: nll_b(*p), [0.35, np.log(0.02)], method="Nelder-Mead",
                          options={"xatol": 1e-12, "fatol": 1e-14, "maxiter": 20000})
fit_b = optimize.minimize(lambda p: nll_b(*p), fit_b.x, method="BFGS", options={"gtol": 1e-11})
x50_b, logw_b = fit_b.x
floor_b = nll_b(x50_b, logw_b)
half_chi2 = 0.5 * stats.chi2.ppf(0.95, 1)


def excess_x50(v):
    r = optimize.minimize_scalar(lambda q: nll_b(v, q), bracket=(logw_b - 1, logw_b + 1), tol=1e-12)
    return r.fun - floor_b - half_chi2


def excess_logw(q):
    r = optimize.minimize_scalar(lambda v: nll_b(v, q), bracket=(x50_b - 0.01, x50_b + 0.01), tol=1e-12)
    return r.fun - floor_b - half_chi2


def crossing(f, at, step):
    out = at + step
    while f(out) < 0:
        out += step
    return optimize.brentq(f, out - step, out, xtol=1e-13)


write("boundary_sample.tsv", ["x", "y"], [(float(a), int(b)) for a, b in zip(x_b, y_b)])
write("boundary_sample.ref.tsv",
      ["x50", "width", "log_likelihood", "x50_low", "x50_high", "width_low", "width_high"],
      [(float(x50_b), float(np.exp(logw_b)), -floor_b, crossing(excess_x50, x50_b, -0.002),
        crossing(excess_x50, x50_b, 0.002), float(np.exp(crossing(excess_logw, logw_b, -0.1))),
        float(np.exp(crossing(excess_logw, logw_b, 0.1))))])


# Profile-likelihood interval of alpha (analysis::profile_alpha) on the divergence points,
# relative residuals: chi^2 minimised over (ln(mu_c - max mu), ln A, t0) with alpha held --
# over (ln A, t0) when mu_c is held at 0.352 too -- from several starts (a log-spaced scan of
# gaps), and the two alphas where it rises z^2 above its minimum, by brentq. No rng.
sig_r = (np.log(hi) - np.log(lo)) / (2 * z)
span_r = mu.max() - mu.min()


def chi2_alpha_held(al, mc_held=None):
    gaps = [mc_held - mu.max()] if mc_held else np.geomspace(1e-4 * span_r, 10 * span_r, 15)
    best_c = np.inf
    for g in gaps:
        for t_start in (0.0, 0.5 * tbar.min()):
            u = (mu.max() + g - mu) ** (-al)
            a_start = max(np.median((tbar - t_start) / u), 1e-300)

            def res(p):
                lg, la, t = (np.log(g), p[0], p[1]) if mc_held else p
                return (np.log(t + np.exp(la) * (mu.max() + np.exp(lg) - mu) ** (-al))
                        - np.log(tbar)) / sig_r

            p0 = [np.log(a_start), t_start] if mc_held else [np.log(g), np.log(a_start), t_start]
            lb = [-700, 0.0] if mc_held else [np.log(1e-12), -700, 0.0]
            ub = [700, tbar.min()] if mc_held else [np.log(100 * span_r), 700, tbar.min()]
            r = optimize.least_squares(res, np.clip(p0, lb, ub), method="trf", bounds=(lb, ub),
                                       xtol=1e-15, ftol=1e-15, gtol=1e-15, max_nfev=20000)
            best_c = min(best_c, 2 * r.cost)
    return best_c


rows = []
for mc_held in (None, 0.352):
    grid = np.linspace(0.3, 3.0, 28)
    profile_alpha_grid = [chi2_alpha_held(a, mc_held) for a in grid]
    k = int(np.argmin(profile_alpha_grid))
    a_best = optimize.minimize_scalar(lambda a: chi2_alpha_held(a, mc_held),
                                      bracket=(grid[k - 1], grid[k], grid[k + 1]), tol=1e-10).x
    c_min = chi2_alpha_held(a_best, mc_held)
    excess = lambda a: chi2_alpha_held(a, mc_held) - c_min - z * z
    lo_a = optimize.brentq(excess, grid[0] if excess(grid[0]) > 0 else 1e-8, a_best, xtol=1e-12)
    hi_a = optimize.brentq(excess, a_best, grid[-1], xtol=1e-12)
    rows.append(("free" if mc_held is None else mc_held, float(z * z), float(a_best),
                 float(lo_a), float(hi_a)))
write("divergence_alpha_profile.ref.tsv", ["mu_c", "delta_chi2", "alpha", "low", "high"], rows)


# t0 fitted within a range (DivergenceOptions::t0_min, t0_max) that excludes the free optimum
# (t0 = 502): the fit, and the profile intervals of mu_c and alpha with t0 bounded to it, the
# other parameters free, relative residuals. scipy's bounded least_squares from several
# starts; the limits by brentq. No rng.
T0_RANGE = (520.0, 560.0)


def best_bounded(res, starts, lb, ub):
    best_r = None
    for p0 in starts:
        r = optimize.least_squares(res, np.clip(p0, lb, ub), method="trf", bounds=(lb, ub),
                                   xtol=1e-15, ftol=1e-15, gtol=1e-15, max_nfev=20000)
        if best_r is None or r.cost < best_r.cost:
            best_r = r
    return best_r


def ranged_res(lg, al, la, t):
    return (np.log(t + np.exp(la) * (mu.max() + np.exp(lg) - mu) ** (-al)) - np.log(tbar)) / sig_r


gaps_r = np.geomspace(1e-4 * span_r, 10 * span_r, 15)
lb_r = [np.log(1e-12), 1e-8, -700, T0_RANGE[0]]
ub_r = [np.log(100 * span_r), 20.0, 700, T0_RANGE[1]]


def start_for(g, al, t):
    u = (mu.max() + g - mu) ** (-al)
    return [np.log(g), al, np.log(max(np.median((tbar - t) / u), 1e-300)), t]


fit_r = best_bounded(lambda p: ranged_res(*p),
                     [start_for(g, al, t) for g in gaps_r for al in (0.7, 1.3, 2.0)
                      for t in T0_RANGE], lb_r, ub_r)
chi2_r = 2 * fit_r.cost


def chi2_mu_c_ranged(mc):
    g = mc - mu.max()
    r = best_bounded(lambda p: ranged_res(np.log(g), *p),
                     [start_for(g, al, t)[1:] for al in (0.5, 1.0, 1.5, 2.5, 4.0) for t in T0_RANGE],
                     lb_r[1:], ub_r[1:])
    return 2 * r.cost


def chi2_alpha_ranged(al):
    r = best_bounded(lambda p: ranged_res(p[0], al, p[1], p[2]),
                     [[s[0], s[2], s[3]] for g in gaps_r for t in T0_RANGE
                      for s in [start_for(g, al, t)]],
                     [lb_r[0], lb_r[2], lb_r[3]], [ub_r[0], ub_r[2], ub_r[3]])
    return 2 * r.cost


mc_fit, al_fit = mu.max() + np.exp(fit_r.x[0]), fit_r.x[1]
ex_mc = lambda mc: chi2_mu_c_ranged(mc) - chi2_r - z * z
ex_al = lambda a: chi2_alpha_ranged(a) - chi2_r - z * z
write("divergence_t0_range.ref.tsv",
      ["t0_min", "t0_max", "mu_c", "alpha", "t0", "A", "chi2", "delta_chi2", "mu_c_low",
       "mu_c_high", "alpha_low", "alpha_high"],
      [(T0_RANGE[0], T0_RANGE[1], float(mc_fit), float(al_fit), float(fit_r.x[3]),
        float(np.exp(fit_r.x[2])), float(chi2_r), float(z * z),
        float(optimize.brentq(ex_mc, mu.max() + 1e-9, mc_fit, xtol=1e-14)),
        float(optimize.brentq(ex_mc, mc_fit, mc_fit + 0.5, xtol=1e-14)),
        float(optimize.brentq(ex_al, 1e-3, al_fit, xtol=1e-12)),
        float(optimize.brentq(ex_al, al_fit, 10.0, xtol=1e-12)))])
