#!/usr/bin/python3
"""Does Delta = std(t_c) / mean(t_c) rise toward mu_c (PRL Fig. 4b)? Per friction of an
ensemble table (postprocess ensemble's columns mu_s, mu, delta), Spearman's rank correlation
of Delta with the measured mu, and its one-sided permutation p (the chance that Delta put in
random order rises at least as much): a test of "rising" that assumes no shape of the rise.
Groups without a Delta (no arrest), or with one arrested run (whose Delta is 0 by
construction), are left out. Debian's python3-scipy (scripts/setup.sh).
    /usr/bin/python3 bench/delta_trend.py ENSEMBLE.tsv [PERMUTATIONS]
Output: TSV, one row per mu_s: groups, rho, p, the smallest and largest Delta.
"""
import sys

import numpy as np
from scipy import stats


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit("usage: delta_trend.py ENSEMBLE.tsv [PERMUTATIONS]")
    permutations = int(sys.argv[2]) if len(sys.argv) == 3 else 20000
    try:
        lines = [l.rstrip("\n").split("\t") for l in open(sys.argv[1]) if not l.startswith("#")]
    except OSError as e:
        sys.exit(f"delta_trend.py: {sys.argv[1]}: {e.strerror}")
    header, rows = lines[0], lines[1:]
    missing = [k for k in ("mu_s", "mu", "delta") if k not in header]
    if missing:
        sys.exit(f"delta_trend.py: {sys.argv[1]}: no column {missing[0]} (postprocess ensemble's table?)")
    col = {k: header.index(k) for k in ("mu_s", "mu", "delta")}
    arrested = header.index("n_arrested") if "n_arrested" in header else None
    groups = {}
    for r in rows:
        if "NA" in (r[col["mu"]], r[col["delta"]]):
            continue
        if arrested is not None and int(r[arrested]) < 2:
            continue
        groups.setdefault(r[col["mu_s"]], []).append((float(r[col["mu"]]), float(r[col["delta"]])))
    print("mu_s\tgroups\tspearman_rho\tp_rising\tdelta_min\tdelta_max")
    rng = np.random.default_rng(1)
    for mu_s, points in groups.items():
        x, d = np.array(points).T
        if len(x) < 3:
            print(f"{mu_s}\t{len(x)}\tNA\tNA\t{d.min():.3f}\t{d.max():.3f}")
            continue
        rho = stats.spearmanr(x, d)[0]
        null = np.array([stats.spearmanr(x, rng.permutation(d))[0] for _ in range(permutations)])
        p = (1 + np.sum(null >= rho - 1e-12)) / (permutations + 1)
        print(f"{mu_s}\t{len(x)}\t{rho:.3f}\t{p:.4f}\t{d.min():.3f}\t{d.max():.3f}")


main()
