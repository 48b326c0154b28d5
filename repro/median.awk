# An insertion sort of a[1..n] (a window holds a few dozen samples, a group a few hundred
# runs) and the median of a[1..n], for repro/flow_state.sh and repro/collapse_time.sh.
function sort(a, n,    i, j, v) {
    for (i = 2; i <= n; i++) { v = a[i]; for (j = i - 1; j >= 1 && a[j] > v; j--) a[j + 1] = a[j]; a[j + 1] = v }
}
function median(a, n) { sort(a, n); return (n % 2) ? a[(n + 1) / 2] : (a[n / 2] + a[n / 2 + 1]) / 2 }
