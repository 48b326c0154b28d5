#!/usr/bin/env python3
"""Table of the stress-control candidates from the runs of bench/control_modes.sh.

Usage: control_modes_table.py WORK_DIR NAME [NAME ...]
Every quantity is computed from the simulate time series (sampled every 20 tau0) and records:
  rebound    largest drop of phi below its running maximum after phi first reached 0.5, over
             the group and density runs (those that arrest); the flows are listed apart
  runaway    runs that ended as runaway flows / all runs of the candidate
  flow       per flow run: end (t_max or runaway), gamma_dot factor = max(max/median,
             median/min) over the last half, mu of the time-averaged stress over the last half
             minus the applied ratio
  group      arrested of 4, spread (max - min) of the record's mu, mean mu minus the ratio
  floor      median gamma_dot (deviatoric, and full sqrt(2 D:D)) over the hold after arrest
             (t > t_c + 1000), median of the 4 runs
  density    largest |phi_i - phi_j| between the three sub-critical seed-1 runs up to the first
             arrest, and the time the flowing run first differs from them by > 0.01
  bias       bias of the flowing mu from the quench and the volume drag (bench/quench_bias),
             over the second half of the two flows, where the candidate has either
"""
import math
import os
import sys

import numpy as np


def series(path):
    with open(path) as f:
        lines = [l for l in f if not l.startswith('#')]
    head = lines[0].split()
    data = np.array([[float(x) for x in l.split()] for l in lines[1:]])
    return {k: data[:, i] for i, k in enumerate(head)}


def record(path):
    f = open(path).read().split()
    return {'arrested': f[5] == '1', 't_c': float(f[6]), 't_max': float(f[7]), 'mu': float(f[8]),
            'phi': float(f[9]), 'tau_a': float(f[1]), 'p_a': float(f[2])}


def rebound(s):
    phi = s['phi']
    hit = np.nonzero(phi >= 0.5)[0]
    if len(hit) == 0:
        return float('nan')
    tail = phi[hit[0]:]
    return float(np.max(np.maximum.accumulate(tail) - tail))


def invariants(sig):
    p = np.trace(sig) / 3.0
    dev = sig - p * np.eye(3)
    return p, math.sqrt(0.5 * np.sum(dev * dev))


def mean_stress(s, t_from):
    m = s['t'] >= t_from
    sig = np.zeros((3, 3))
    for a, b in [('x', 'x'), ('x', 'y'), ('x', 'z'), ('y', 'y'), ('y', 'z'), ('z', 'z')]:
        i, j = 'xyz'.index(a), 'xyz'.index(b)
        sig[i, j] = sig[j, i] = np.mean(s['cauchy_' + a + b][m])
    return sig


def main():
    work, names = sys.argv[1], sys.argv[2:]
    rows = []
    for name in names:
        def path(key, ext):
            return os.path.join(work, f'{name}.{key}.{ext}')
        keys = ['flow_mu1', 'flow_mu0.001'] + [f'group_{k}' for k in range(1, 5)] + \
            ['density_0', 'density_0.1']
        runaway = sum('runaway' in open(path(k, 'err')).read() for k in keys)
        S = {k: series(path(k, 'series')) for k in keys}
        R = {k: record(path(k, 'rec')) for k in keys}
        reb = max(rebound(S[k]) for k in keys[2:])
        flows = []
        for k in keys[:2]:
            s, r = S[k], R[k]
            end = 'runaway' if 'runaway' in open(path(k, 'err')).read() else (
                'arrested' if r['arrested'] else 't_max')
            t_end = s['t'][-1]
            g = s['gamma_dot'][s['t'] >= t_end / 2]
            med = float(np.median(g))
            factor = max(g.max() / med, med / g.min()) if g.min() > 0 else float('inf')
            p, tau = invariants(mean_stress(s, t_end / 2))
            ratio = r['tau_a'] / r['p_a']
            phi_end = float(np.mean(s['phi'][s['t'] >= t_end / 2]))
            flows.append(f"{end}, t {t_end:.0f}, x{factor:.2f}, mu {tau / p:.3f} "
                         f"({tau / p - ratio:+.3f}), phi {phi_end:.3f}")
        groups = [R[f'group_{k}'] for k in range(1, 5)]
        arrested = [g for g in groups if g['arrested']]
        ratio = groups[0]['tau_a'] / groups[0]['p_a']
        mus = [g['mu'] for g in arrested]
        spread = (max(mus) - min(mus)) if mus else float('nan')
        floors, floors_full = [], []
        for k in range(1, 5):
            s, r = S[f'group_{k}'], R[f'group_{k}']
            if r['arrested']:
                m = s['t'] > r['t_c'] + 1000
                if m.any():
                    floors.append(float(np.median(s['gamma_dot'][m])))
                    floors_full.append(float(np.median(s['gamma_dot_full'][m])))
        floor = (f"{np.median(floors):.1e} / {np.median(floors_full):.1e}" if floors
                 else "n/a")
        sub = ['density_0', 'density_0.1', 'group_1']
        t_first = min(R[k]['t_c'] if R[k]['arrested'] else S[k]['t'][-1] for k in sub)
        t_grid = np.arange(0.0, t_first, 20.0)
        interp = {k: np.interp(t_grid, S[k]['t'], S[k]['phi']) for k in sub + ['flow_mu1']}
        gap = max(float(np.max(np.abs(interp[a] - interp[b])))
                  for a in sub for b in sub if a < b)
        mean_sub = np.mean([interp[k] for k in sub], axis=0)
        dep = np.nonzero(np.abs(interp['flow_mu1'] - mean_sub) > 0.01)[0]
        departs = f"{t_grid[dep[0]]:.0f}" if len(dep) else "never"
        bias = []
        for k in ['mu1', 'mu0.001']:
            bp = os.path.join(work, f'{name}.bias_{k}')
            if os.path.exists(bp) and os.path.getsize(bp):
                f = open(bp).read().split()
                bias.append(f"{float(f[6]):+.1e}")
        rows.append([name, f"{reb:.3f}", f"{runaway}/{len(keys)}", flows[0], flows[1],
                     f"{len(arrested)}/4 at {ratio:g}: " + ", ".join(f"{m:.3f}" for m in mus),
                     f"{spread:.3f}", f"{np.mean(mus) - ratio:+.3f}" if mus else "n/a",
                     ", ".join(f"{g['t_c']:.0f}" for g in arrested), floor,
                     f"{gap:.3f} to t = {t_first:.0f}", departs,
                     " / ".join(bias) if bias else "0 (no quench, no drag)"])
    head = ["candidate", "rebound", "runaway", "flow mu_s = 1, 0.5 p_a",
            "flow mu_s = 0.001, 0.3 p_a", "group mu", "group spread", "group mu - ratio",
            "group t_c", "floor (deviatoric / full)", "phi gap", "flow departs at t", "quench + drag bias of mu"]
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for r in rows:
        print("| " + " | ".join(r) + " |")


if __name__ == '__main__':
    main()
