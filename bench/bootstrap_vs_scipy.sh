#!/usr/bin/env bash
# Times postprocess's bootstrap (bench_bootstrap, 1 thread) against scipy.stats.bootstrap
# (vectorized, BCa, B = 1e5, n = 1000, the same data, mean and Delta) in one session, five
# repeats each, and prints the medians and their ratio. Needs Debian's python3-scipy.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${FLOWARREST_BUILD_DIR:-$root/build}/bin/bench_bootstrap"
data="$(mktemp)"
trap 'rm -f "$data"' EXIT
/usr/bin/python3 - "$data" <<'PY'
import sys, numpy as np
np.savetxt(sys.argv[1], np.random.default_rng(1).lognormal(5.0, 1.0, 1000), fmt="%.17g")
PY
ours=$("$bin" --data "$data" --resamples 100000 --threads 1 --repeat 5 | tail -n +2 | cut -f4 | sort -g | sed -n 3p)
ours2=$("$bin" --data "$data" --resamples 100000 --threads 2 --repeat 5 | tail -n +2 | cut -f4 | sort -g | sed -n 3p)
theirs=$(/usr/bin/python3 - "$data" <<'PY'
import sys, time, numpy as np
from scipy import stats
t = np.loadtxt(sys.argv[1])
def delta(x, axis=-1):
    return np.std(x, axis=axis) / np.mean(x, axis=axis)
times = []
for r in range(5):
    t0 = time.perf_counter()
    for fn in (np.mean, delta):
        stats.bootstrap((t,), fn, n_resamples=100000, method="BCa", vectorized=True,
                        batch=None, random_state=np.random.default_rng(r))
    times.append(time.perf_counter() - t0)
print(sorted(times)[2])
PY
)
printf 'implementation\tmedian_seconds\n'
printf 'flowarrest_1_thread\t%s\nflowarrest_2_threads\t%s\nscipy_1.10_vectorized\t%s\n' "$ours" "$ours2" "$theirs"
/usr/bin/python3 -c "print('speedup_1_thread\t%.1f' % ($theirs / $ours)); print('ns_per_draw_1_thread\t%.2f' % ($ours * 1e9 / 1e8))"
