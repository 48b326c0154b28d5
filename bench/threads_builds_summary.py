#!/usr/bin/env python3
"""Summarises bench/threads_builds.sh rows (one file per mu_s), in M particle-steps/s: per
build and thread count the median and best run and the median seconds in forces; each build's
paired ratio to the first build (the median over repeats of the two runs' ratio); and each
build's two-thread speed-up as median over median, paired (each repeat's own two runs) and
best (the best two-thread run over the median one-thread run)."""
import statistics
import sys


def summarise(path):
    runs = {}
    builds = []
    trips = []
    with open(path) as f:
        for line in f:
            if line.startswith('# round_trip_ns'):
                trips.append(float(line.split()[2]))
                continue
            if not line.strip() or line.startswith('#') or line.startswith('mu_s'):
                continue
            mu, repeat, build, threads, rate, forces = line.rstrip('\n').split('\t')[:6]
            if build not in builds:
                builds.append(build)
            runs[(repeat, build, threads)] = (float(rate) / 1e6, float(forces))
    if not runs:
        sys.exit('threads_builds_summary: no rows in ' + path)
    repeats = sorted({k[0] for k in runs}, key=int)

    def col(build, threads, field=0):
        return [runs[(r, build, threads)][field] for r in repeats if (r, build, threads) in runs]

    def paired(a, ta, b, tb):
        return statistics.median(runs[(r, b, tb)][0] / runs[(r, a, ta)][0] for r in repeats
                                 if (r, a, ta) in runs and (r, b, tb) in runs)

    print('# %s: mu_s %s, %d repeats, round trip %.0f-%.0f ns' % (
        path, mu, len(repeats), min(trips, default=float('nan')), max(trips, default=float('nan'))))
    print('build\tone_median\tone_best\ttwo_median\ttwo_best\tforces_one_s\tforces_two_s\t'
          'one_over_first_paired\ttwo_over_first_paired\tspeedup_median\tspeedup_paired\tspeedup_best')
    first = builds[0]
    for b in builds:
        one, two = col(b, '1'), col(b, '2')
        print('%s\t%.2f\t%.2f\t%.2f\t%.2f\t%.3f\t%.3f\t%.3f\t%.3f\t%.2f\t%.2f\t%.2f' % (
            b, statistics.median(one), max(one), statistics.median(two), max(two),
            statistics.median(col(b, '1', 1)), statistics.median(col(b, '2', 1)),
            paired(first, '1', b, '1'), paired(first, '2', b, '2'),
            statistics.median(two) / statistics.median(one), paired(b, '1', b, '2'),
            max(two) / statistics.median(one)))


if __name__ == '__main__':
    if len(sys.argv) < 2:
        sys.exit('usage: threads_builds_summary.py ROWS.tsv [ROWS.tsv ...]')
    for p in sys.argv[1:]:
        summarise(p)
