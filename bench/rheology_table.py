#!/usr/bin/env python3
"""Mean stresses of steady simple shear from two codes' runs, side by side.

Usage: rheology_table.py SKIP LABEL_A FILES_A LABEL_B FILES_B
       rheology_table.py --header
       rheology_table.py --row N MU_S ERATE SKIP FILES   (one row of tests/data/lammps_rheology.tsv)
FILES is a comma-separated list of time series, one per independent run (its own packing):
TSV with columns strain, p, shear_stress, Z (a header line first). In each run the samples with
strain < SKIP (the start-up) are dropped and the rest averaged; mu = <shear_stress> / <p>. A
code's value is the mean over its runs with the standard error from their spread (runs on
other packings differ by more than one run's own noise suggests: the block error of a single
run is printed beside it, from 10 consecutive blocks). The last row is B - A with Welch's
z = difference / sqrt(se_A^2 + se_B^2).
"""
import math
import sys

BLOCKS = 10
NAMES = ("p", "shear stress", "mu", "Z")


def read(path, skip):
    rows = []
    with open(path) as f:
        header = f.readline().split()
        index = [header.index(c) for c in ("strain", "p", "shear_stress", "Z")]
        for line in f:
            v = line.split()
            if v and float(v[index[0]]) >= skip:
                rows.append([float(v[k]) for k in index[1:]])
    if len(rows) < 2 * BLOCKS:
        sys.exit(f"rheology_table.py: {path}: {len(rows)} samples after strain {skip}, need {2 * BLOCKS}")
    return rows


def run_means(rows):
    """(p, shear, mu, Z) of one run and the block standard error of each."""
    def window(chunk):
        p = sum(r[0] for r in chunk) / len(chunk)
        s = sum(r[1] for r in chunk) / len(chunk)
        z = sum(r[2] for r in chunk) / len(chunk)
        return [p, s, s / p, z]
    size = len(rows) // BLOCKS
    blocks = [window(rows[b * size:(b + 1) * size]) for b in range(BLOCKS)]
    means = window(rows)
    ses = []
    for k in range(4):
        m = sum(b[k] for b in blocks) / BLOCKS
        ses.append(math.sqrt(sum((b[k] - m) ** 2 for b in blocks) / (BLOCKS - 1) / BLOCKS))
    return means, ses


def combine(paths, skip):
    """Per quantity: mean over runs, its standard error, the run-to-run sd, the mean block se."""
    runs = [run_means(read(p, skip)) for p in paths]
    n = len(runs)
    out = []
    for k in range(4):
        vals = [r[0][k] for r in runs]
        mean = sum(vals) / n
        block_se = sum(r[1][k] for r in runs) / n
        if n > 1:
            sd = math.sqrt(sum((v - mean) ** 2 for v in vals) / (n - 1))
            se = sd / math.sqrt(n)
        else:
            sd, se = float("nan"), block_se
        out.append((mean, se, sd, block_se))
    return out, n


def strain_end(path):
    with open(path) as f:
        f.readline()
        return max(float(line.split()[0]) for line in f if line.strip())


def main():
    argv = sys.argv[1:]
    if argv == ["--header"]:
        cells = ["N", "mu_s", "erate", "strain_from", "strain_to", "runs"]
        for q in ("p", "shear_stress", "mu", "Z"):
            cells += [q, q + "_se", q + "_sd"]
        print("\t".join(cells))
        return
    if len(argv) == 6 and argv[0] == "--row":
        paths = argv[5].split(",")
        res, n = combine(paths, float(argv[4]))
        cells = [argv[1], argv[2], argv[3], f"{float(argv[4]):g}", f"{strain_end(paths[0]):g}", str(n)]
        for mean, se, sd, _ in res:
            cells += [f"{mean:.9g}", f"{se:.3g}", f"{sd:.3g}"]
        print("\t".join(cells))
        return
    if len(argv) != 5:
        sys.exit(__doc__)
    skip = float(argv[0])
    a, na = combine(argv[2].split(","), skip)
    b, nb = combine(argv[4].split(","), skip)
    print("code\truns\t" + "\t".join(NAMES) + "\t(one run's block se of mu)")
    for label, res, n in ((argv[1], a, na), (argv[3], b, nb)):
        print(f"{label}\t{n}\t" + "\t".join(f"{m:.5g} +- {se:.2g}" for m, se, _, _ in res)
              + f"\t{res[2][3]:.2g}")
    cells = []
    for k in range(4):
        d = b[k][0] - a[k][0]
        se = math.hypot(a[k][1], b[k][1])
        cells.append(f"{d / a[k][0]:+.2%} (z {d / se:+.1f})")
    print(f"{argv[3]} - {argv[1]}\t\t" + "\t".join(cells))


main()
