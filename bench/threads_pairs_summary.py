#!/usr/bin/env python3
"""Summarises bench/threads_pairs.sh rows (any number of files, one table per mu_s), in M
particle-steps/s: medians and best runs of each build on one and two threads, the median of
each repeat's new/old ratio, and the two-thread speed-ups (median over median, and the best
two-thread run over the median one-thread run: interference on a shared host only slows a run,
so the best run is the nearest to the machine undisturbed; and the median over repeats of each
repeat's own two-thread over one-thread ratio, whose runs are seconds apart)."""
import statistics
import sys


def main(paths):
    rows = []
    for path in paths:
        with open(path) as f:
            header = f.readline().rstrip('\n').split('\t')
            for line in f:
                if line.strip() and not line.startswith('mu_s'):
                    rows.append(dict(zip(header, line.rstrip('\n').split('\t'))))
    if not rows:
        sys.exit('threads_pairs_summary: no rows in ' + ' '.join(paths))
    print('mu_s\trepeats\tround_trip_ns\told_1\told_2\told_2_best\tnew_1\tnew_2\tnew_2_best\t'
          'new_over_old_2_paired\tnew_over_old_1_paired\told_speedup\tnew_speedup\t'
          'old_speedup_best\tnew_speedup_best\told_speedup_paired\tnew_speedup_paired')
    for mu in dict.fromkeys(r['mu_s'] for r in rows):
        group = [r for r in rows if r['mu_s'] == mu]
        col = {k: [float(r[k]) / 1e6 for r in group] for k in ('old_1', 'old_2', 'new_1', 'new_2')}
        trips = [float(r[k]) for r in group for k in ('round_trip_ns_before', 'round_trip_ns_after')]
        med = {k: statistics.median(v) for k, v in col.items()}
        paired = lambda a, b: statistics.median(y / x for x, y in zip(col[a], col[b]))
        print('%s\t%d\t%.0f-%.0f\t%.2f\t%.2f\t%.2f\t%.2f\t%.2f\t%.2f\t%.3f\t%.3f\t%.2f\t%.2f\t%.2f\t%.2f'
              '\t%.2f\t%.2f' % (
            mu, len(group), min(trips), max(trips), med['old_1'], med['old_2'], max(col['old_2']),
            med['new_1'], med['new_2'], max(col['new_2']), paired('old_2', 'new_2'),
            paired('old_1', 'new_1'), med['old_2'] / med['old_1'], med['new_2'] / med['new_1'],
            max(col['old_2']) / med['old_1'], max(col['new_2']) / med['new_1'],
            paired('old_1', 'old_2'), paired('new_1', 'new_2')))


if __name__ == '__main__':
    main(sys.argv[1:])
