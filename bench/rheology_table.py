#!/usr/bin/env python3
"""Mean stresses of steady simple shear from two codes' time series, side by side.

Usage: rheology_table.py SKIP LABEL_A SERIES_A LABEL_B SERIES_B
       rheology_table.py --header
       rheology_table.py --row N MU_S ERATE SKIP SERIES   (one row of tests/data/lammps_rheology.tsv)
Each SERIES is a TSV with columns strain, p, shear_stress, Z (a header line first). Samples with
strain < SKIP (the start-up) are dropped; the rest is cut into 10 consecutive blocks, and each
quantity is given as the mean with the standard error of the 10 block means (the samples are
correlated over a strain of order 0.1; blocks much longer than that are nearly independent).
mu = <shear_stress> / <p>, its error from the block means of the ratio. The last row is
B - A with z = difference / sqrt(se_A^2 + se_B^2).
"""
import math
import sys

BLOCKS = 10
COLUMNS = ("p", "shear_stress", "Z")


def read(path, skip):
    with open(path) as f:
        header = f.readline().split()
        index = {name: header.index(name) for name in ("strain",) + COLUMNS}
        rows = []
        for line in f:
            v = line.split()
            if not v:
                continue
            if float(v[index["strain"]]) >= skip:
                rows.append([float(v[index[c]]) for c in COLUMNS])
    if len(rows) < 2 * BLOCKS:
        sys.exit(f"rheology_table.py: {path}: {len(rows)} samples after strain {skip}, need {2 * BLOCKS}")
    return rows


def blocked(rows):
    size = len(rows) // BLOCKS
    means = []
    for b in range(BLOCKS):
        chunk = rows[b * size:(b + 1) * size]
        m = [sum(r[k] for r in chunk) / len(chunk) for k in range(len(COLUMNS))]
        m.append(m[1] / m[0])  # mu of the block
        means.append(m)
    out = []
    for k in range(len(COLUMNS) + 1):
        vals = [m[k] for m in means]
        mean = sum(vals) / BLOCKS
        sd = math.sqrt(sum((x - mean) ** 2 for x in vals) / (BLOCKS - 1))
        out.append((mean, sd / math.sqrt(BLOCKS)))
    # mu of the whole window, error from the block ratios
    out[3] = (out[1][0] / out[0][0], out[3][1])
    return out


REFERENCE_HEADER = ("N\tmu_s\terate\tstrain_from\tstrain_to\tp\tp_se\tshear_stress\t"
                    "shear_stress_se\tmu\tmu_se\tZ\tZ_se")


def reference_row(n, mu_s, erate, skip, path):
    res = blocked(read(path, skip))
    with open(path) as f:
        f.readline()
        strain_to = max(float(line.split()[0]) for line in f if line.strip())
    cells = [n, mu_s, erate, f"{skip:g}", f"{strain_to:g}"]
    for k in (0, 1, 3, 2):
        cells += [f"{res[k][0]:.9g}", f"{res[k][1]:.3g}"]
    print("\t".join(cells))


def main():
    if len(sys.argv) == 2 and sys.argv[1] == "--header":
        print(REFERENCE_HEADER)
        return
    if len(sys.argv) == 7 and sys.argv[1] == "--row":
        reference_row(sys.argv[2], sys.argv[3], sys.argv[4], float(sys.argv[5]), sys.argv[6])
        return
    if len(sys.argv) != 6:
        sys.exit(__doc__)
    skip = float(sys.argv[1])
    a = blocked(read(sys.argv[3], skip))
    b = blocked(read(sys.argv[5], skip))
    names = ("p", "shear stress", "mu", "Z")
    order = (0, 1, 3, 2)
    print("code\t" + "\t".join(names))
    for label, res in ((sys.argv[2], a), (sys.argv[4], b)):
        print(label + "\t" + "\t".join(f"{res[k][0]:.5g} +- {res[k][1]:.2g}" for k in order))
    cells = []
    for k in order:
        d = b[k][0] - a[k][0]
        se = math.hypot(a[k][1], b[k][1])
        rel = d / a[k][0] if a[k][0] else float("nan")
        cells.append(f"{rel:+.2%} (z {d / se:+.1f})" if se > 0 else f"{rel:+.2%}")
    print(f"{sys.argv[4]} - {sys.argv[2]}\t" + "\t".join(cells))


main()
