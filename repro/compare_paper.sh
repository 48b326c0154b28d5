#!/usr/bin/env bash
# The side-by-side table of docs/reproduction.md: each quantity at each friction, the PRL's
# value, the target range of issue 10, ours with its 95% interval (estimate +- 1.96 standard
# errors of tabulate's table), whether our estimate lies in the target range (and by how much
# it misses), and the precision target: mu_c's 95% half-width <= 0.03, alpha's relative
# error <= 50%; phi_c within 0.01 of the PRL. The model-free bracket of mu_c (tabulate's
# mu_c_bracket_lo/hi: the measured mu where at least half the runs arrested by t_max, and at
# the next ratio, where fewer did) is shown beside the fit, and so is the profile-likelihood
# interval of mu_c (tabulate's mu_c_lo/hi, docs/statistics.md) when the table has it, and
# alpha's (alpha_lo/hi).
# PRL values: mu_c = 0.35 (mu_s = 1), ~0.25 (0.065), ~0.12 (0.001); phi_c = 0.59 (1), 0.64
# (0.001) (text and Fig. 5; 0.065 read "in between"); alpha ~ 1 at the ends, > 1 between
# (Fig. 5b: read as 1 at mu_s = 0.001 and 1; at 0.065 "> 1").
# Usage: bash repro/compare_paper.sh TABLE.tsv [LABEL]   (Markdown on stdout)
set -euo pipefail
table="${1:?usage: compare_paper.sh TABLE.tsv [LABEL]}"
label="${2:-ours}"
[ -s "$table" ] || { echo "compare_paper.sh: $table: no such file or empty" >&2; exit 2; }
awk -F'\t' -v label="$label" '
function num(x) { return x != "" && x != "NA" && x != "--" }
function interval(v, e) { return sprintf("%.3f [%.3f, %.3f]", v, v - 1.96 * e, v + 1.96 * e) }
function in_range(v, lo, hi) { return (v >= lo && v <= hi) ? "yes" : sprintf("no (by %.3f)", v < lo ? lo - v : v - hi) }
/^#/ { next }
!have_header { for (i = 1; i <= NF; i++) col[$i] = i; have_header = 1; next }
{
    mu_s = $col["mu_s"] + 0
    key = (mu_s == 1) ? "1" : (mu_s == 0.065) ? "0.065" : (mu_s == 0.001) ? "0.001" : ""
    if (key == "") next
    mc = $col["mu_c"]; mce = $col["mu_c_err"]; pc = $col["phi_c"]; pce = $col["phi_c_err"]
    al = $col["alpha"]; ale = $col["alpha_err"]
    if (num(mc) && num(mce))
        printf "| mu_c | %s | %s | [%.2f, %.2f], half-width <= 0.03 | %s | %s | %.3f: %s |\n", key, paper_mu[key],
            lo_mu[key], hi_mu[key], interval(mc, mce), in_range(mc, lo_mu[key], hi_mu[key]), 1.96 * mce, (1.96 * mce <= 0.03 ? "met" : "missed")
    else
        printf "| mu_c | %s | %s | [%.2f, %.2f], half-width <= 0.03 | not determined (%s) | -- | missed |\n", key, paper_mu[key],
            lo_mu[key], hi_mu[key], (num(mc) ? "no error" : "no fit")
    # The profile-likelihood interval of mu_c (mu_c_lo/hi of powerlaw), asymmetric near the
    # divergence: in the range when it overlaps the target.
    if ("mu_c_lo" in col && num(mc) && num($col["mu_c_lo"])) {
        pl = $col["mu_c_lo"]; ph = $col["mu_c_hi"]
        if (num(ph))
            printf "| mu_c, profile interval | %s | %s | [%.2f, %.2f], half-width <= 0.03 | %.3f [%.3f, %.3f] | %s | %.3f: %s |\n", key, paper_mu[key],
                lo_mu[key], hi_mu[key], mc, pl, ph, (ph >= lo_mu[key] && pl <= hi_mu[key] ? "overlaps" : sprintf("no (by %.3f)", pl > hi_mu[key] ? pl - hi_mu[key] : lo_mu[key] - ph)),
                (ph - pl) / 2, ((ph - pl) / 2 <= 0.03 ? "met" : "missed")
        else
            printf "| mu_c, profile interval | %s | %s | [%.2f, %.2f], half-width <= 0.03 | %.3f [%.3f, no upper limit] | %s | missed |\n", key, paper_mu[key],
                lo_mu[key], hi_mu[key], mc, pl, (pl <= hi_mu[key] ? "overlaps" : sprintf("no (by %.3f)", pl - hi_mu[key]))
    }
    bl = $col["mu_c_bracket_lo"]; bh = $col["mu_c_bracket_hi"]
    if (num(bl))
        printf "| mu_c bracket (model-free) | %s | %s | [%.2f, %.2f] | (%.3f, %s) | %s | -- |\n", key, paper_mu[key],
            lo_mu[key], hi_mu[key], bl, (num(bh) ? sprintf("%.3f", bh) : "none flowed"),
            ((num(bh) ? bh : 1e9) >= lo_mu[key] && bl <= hi_mu[key] ? "overlaps" : sprintf("no (by %.3f)", bl > hi_mu[key] ? bl - hi_mu[key] : lo_mu[key] - bh))
    # A phi_c read from one arrested run (tabulate leaves its error NA) is shown, said so.
    if (num(pc)) {
        pci = num(pce) ? interval(pc, pce) : sprintf("%.3f (no interval: one arrested run at that ratio)", pc)
        if (key == "0.065")
            printf "| phi_c | %s | between | between the two ends | %s | see the ends | -- |\n", key, pci
        else
            printf "| phi_c | %s | %.2f | [%.2f, %.2f] | %s | %s | -- |\n", key, phi[key], phi[key] - 0.01, phi[key] + 0.01,
                pci, in_range(pc, phi[key] - 0.01, phi[key] + 0.01)
    } else
        printf "| phi_c | %s | %s | -- | not determined | -- | -- |\n", key, (key == "0.065" ? "between" : phi[key])
    if (num(al) && num(ale))
        printf "| alpha | %s | %s | relative error <= 50%% | %s | %s | %.0f%%: %s |\n", key, (key == "0.065" ? "> 1" : "~1"),
            interval(al, ale), (key == "0.065" ? (al - 1.96 * ale > 1 ? "> 1: yes" : "> 1 not shown") : ((1 >= al - 1.96 * ale && 1 <= al + 1.96 * ale) ? "1 inside: yes" : "1 outside")),
            100 * ale / (al > 0 ? al : 1), (ale <= 0.5 * al ? "met" : "missed")
    else
        printf "| alpha | %s | %s | relative error <= 50%% | not determined | -- | missed |\n", key, (key == "0.065" ? "> 1" : "~1")
    # The profile-likelihood interval of alpha (alpha_lo/hi of powerlaw): its relative error is
    # the half-length over alpha; no upper limit: not determined from above.
    if ("alpha_lo" in col && num(al) && num($col["alpha_lo"])) {
        xl = $col["alpha_lo"]; xh = $col["alpha_hi"]
        if (num(xh))
            printf "| alpha, profile interval | %s | %s | relative error <= 50%% | %.2f [%.2f, %.2f] | %s | %.0f%%: %s |\n", key, (key == "0.065" ? "> 1" : "~1"),
                al, xl, xh, (key == "0.065" ? (xl > 1 ? "> 1: yes" : "> 1 not shown") : ((1 >= xl && 1 <= xh) ? "1 inside: yes" : "1 outside")),
                100 * (xh - xl) / 2 / (al > 0 ? al : 1), ((xh - xl) / 2 <= 0.5 * al ? "met" : "missed")
        else
            printf "| alpha, profile interval | %s | %s | relative error <= 50%% | %.2f [%.2f, no upper limit] | %s | missed |\n", key, (key == "0.065" ? "> 1" : "~1"),
                al, xl, (key == "0.065" ? (xl > 1 ? "> 1: yes" : "> 1 not shown") : (xl <= 1 ? "1 inside: yes" : "1 outside"))
    }
    printf "| runs (arrested) | %s | >= 1e3 per point | -- | %s (%s) | -- | -- |\n", key, $col["n_runs"], $col["n_arrested"]
}
BEGIN {
    paper_mu["1"] = "0.35"; lo_mu["1"] = 0.33; hi_mu["1"] = 0.37
    paper_mu["0.065"] = ">~0.25"; lo_mu["0.065"] = 0.22; hi_mu["0.065"] = 0.28
    paper_mu["0.001"] = ">~0.12"; lo_mu["0.001"] = 0.10; hi_mu["0.001"] = 0.14
    phi["1"] = 0.59; phi["0.001"] = 0.64
    printf "| quantity | mu_s | PRL | issue-10 target | %s, 95%% interval | in the target range? | 95%% half-width / rel. error |\n", label
    printf "|---|---|---|---|---|---|---|\n"
}' "$table"
