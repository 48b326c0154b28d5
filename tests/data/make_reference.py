#!/usr/bin/python3
"""Independent reference values for tests/analysis, computed once with Debian's scipy.

Run with the system python (Debian's python3-scipy; a pyenv python earlier on PATH lacks it):
    /usr/bin/python3 tests/data/make_reference.py tests/data
Writes, for each case: <case>.tsv (columns t, arrested) and <case>.ref.tsv (expected values).
"""
import sys, os
import numpy as np
from scipy import stats, optimize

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
