#!/usr/bin/python3
"""The arrest boundary at a fixed horizon (issue 10's finite-size check): from simulate's
records at one friction, the probability that a run has arrested by T as a logistic function
of the applied ratio r, P(r) = 1 / (1 + exp((r - r50) / w)), fitted by maximum likelihood
(each run a Bernoulli outcome: arrested with t_c <= T, or not). r50 is where half the runs
arrest by T (a model-free-ish mu_c at that horizon), w the width of the boundary: a
transition that sharpens with N has w falling with N. 95% intervals from the profile
likelihood (the r50 or w where -2 ln L rises 3.84 above its minimum, the other parameter
re-fitted).

    /usr/bin/python3 bench/arrest_boundary.py RUNS.tsv [T] [MU_S]

RUNS.tsv: simulate's records (mu_s, tau_a, p_a, ..., arrested, t_c, t_max, ...); T defaults
to the smallest t_max of the records (a run counts as arrested by T if t_c <= T; a run
censored before T is an error, its outcome unknown). Prints one TSV row: N, runs, T, r50, its interval, w, its interval.
Needs Debian's python3-scipy (what tests/data/make_reference.py uses)."""
import sys

import numpy as np
from scipy import optimize


def read_records(path, mu_s):
    rows, cols = [], None
    with open(path) as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            fields = line.rstrip("\n").split("\t")
            if cols is None:
                cols = {name: k for k, name in enumerate(fields)}
                continue
            if mu_s is not None and float(fields[cols["mu_s"]]) != mu_s:
                continue
            rows.append(fields)
    if cols is None or not rows:
        sys.exit(f"arrest_boundary.py: {path}: no records" + (f" at mu_s = {mu_s}" if mu_s else ""))
    get = lambda name: np.array([float(r[cols[name]]) for r in rows])
    return get("tau_a") / get("p_a"), get("arrested"), get("t_c"), get("t_max"), get("N")


def main():
    if len(sys.argv) < 2:
        sys.exit("usage: arrest_boundary.py RUNS.tsv [T] [MU_S]")
    mu_s = float(sys.argv[3]) if len(sys.argv) > 3 else None
    r, arrested, t_c, t_max, n = read_records(sys.argv[1], mu_s)
    T = float(sys.argv[2]) if len(sys.argv) > 2 else float(t_max.min())
    if np.any((arrested == 0) & (t_max < T)):
        sys.exit(f"arrest_boundary.py: some runs were censored before T = {T:g}: their outcome "
                 "at T is unknown (extend them, or choose a smaller T)")
    y = ((arrested == 1) & (t_c <= T)).astype(float)
    if y.all() or not y.any():
        sys.exit("arrest_boundary.py: every run or no run arrested by T: no boundary to fit")

    def nll(p):
        r50, log_w = p
        z = (r - r50) / np.exp(log_w)
        # -ln L with log P = -log(1 + e^z), log(1 - P) = z - log(1 + e^z)
        return float(np.sum(np.logaddexp(0.0, z) - (1.0 - y) * z))

    start = [float(np.mean(r)), np.log(0.02)]
    best = optimize.minimize(nll, start, method="Nelder-Mead",
                             options={"xatol": 1e-10, "fatol": 1e-12, "maxiter": 20000})
    r50, log_w = best.x
    floor = best.fun

    def profile(index, value):
        other = 1 - index

        def f(q):
            p = [0.0, 0.0]
            p[index], p[other] = value, q
            return nll(p)
        res = optimize.minimize_scalar(f, bracket=(best.x[other] - 0.5, best.x[other] + 0.5))
        return res.fun - floor - 3.84

    def limit(index, direction, step, what):
        lo = best.x[index]
        hi = lo + direction * step
        for _ in range(60):
            if profile(index, hi) > 0:
                return optimize.brentq(lambda v: profile(index, v), lo, hi, xtol=1e-9)
            lo, hi = hi, hi + direction * step
        print(f"arrest_boundary.py: no {what} limit within the scan (the outcomes are "
              "nearly separated by r: a step fits them); NA", file=sys.stderr)
        return None

    fmt = lambda v, f=(lambda x: x): "NA" if v is None else f"{f(v):.4f}"
    r_lo, r_hi = limit(0, -1, 0.005, "lower r50"), limit(0, 1, 0.005, "upper r50")
    w_lo, w_hi = limit(1, -1, 0.2, "lower w"), limit(1, 1, 0.2, "upper w")
    print("N\truns\tT\tr50\tr50_lo\tr50_hi\tw\tw_lo\tw_hi")
    print(f"{int(n[0])}\t{len(r)}\t{T:g}\t{r50:.4f}\t{fmt(r_lo)}\t{fmt(r_hi)}\t"
          f"{np.exp(log_w):.4f}\t{fmt(w_lo, np.exp)}\t{fmt(w_hi, np.exp)}")


if __name__ == "__main__":
    main()
