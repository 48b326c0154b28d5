#!/usr/bin/env bash
# Every bad input tried against the three executables (docs/testing.md, "Bad input"): prints a
# Markdown table of the case, the exit code, the number of stderr lines, whether an output
# file was left behind, and the message. Exits 1 if any case breaks the rule (one line naming
# the parameter, file or line; a nonzero exit below 128; no output file).
# Usage: bash scripts/bad_inputs.sh   (about a minute)
set -uo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/build.sh" > /dev/null
bin="${FLOWARREST_BUILD_DIR:-$root/build}/bin"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
"$bin/simulate" --n 100 --t-max 20 --out good.h5 > good.rec
head -c 3000 good.h5 > truncated.h5
head -c 20000 /dev/zero > zeros.h5
printf 'junk\n' > text.h5
printf 'n = many\n' > bad_value.ini
printf 'n = 100\nbogus = 1\n' > unknown_key.ini
printf '1\n2\nabc\n' > notnum.tsv
printf '1\nnan\n' > nan.tsv
printf '1\n-5\n' > negative.tsv
printf '' > empty.tsv
printf 't\tarrested\n1\t1\n2\t3\n' > badflag.tsv
printf 't,arrested\n1,1\n2,x\n' > bad.csv
printf 'mu_s\tmu\n1\t0.1\n' > notbar.tsv
printf 'mu\ttbar\n0.1\t5\n0.2\t-1\n0.3\t9\n0.32\t20\n' > negtbar.tsv
printf 'x\ty\n1\t2\n' > foreign.tsv
printf '3\n3\n3\n' > equal.tsv
printf 'n = 100\nn%%original_token%% = 5\n' > placeholder.ini
printf '1\n2\n3\n' > three.tsv
status=0
printf '| program | case | exit | stderr lines | output left | message |\n|---|---|---|---|---|---|\n'
try() { # PROGRAM CASE ARGS... (output, if any, goes to out.*)
    local program=$1 label=$2
    shift 2
    rm -f out.* 
    "$bin/$program" "$@" > stdout.txt 2> stderr.txt
    local code=$?
    local lines
    lines=$(grep -c . stderr.txt)
    local left=no
    ls out.* > /dev/null 2>&1 && left=yes
    local message
    message=$(head -1 stderr.txt | sed "s|$work/||g; s/|/\\\\|/g")
    local verdict=""
    if [ "$code" -eq 0 ] || [ "$code" -ge 128 ] || [ "$lines" -ne 1 ] || [ "$left" = yes ]; then
        verdict=" **(breaks the rule)**"
        status=1
    fi
    printf '| %s | %s | %s | %s | %s | %s%s |\n' "$program" "$label" "$code" "$lines" "$left" "$message" "$verdict"
}
S=simulate
try $S "unknown option" --no-such 1 --out out.h5
try $S "negative friction" --mu-s -0.1 --out out.h5
try $S "N = 0" --n 0 --out out.h5
try $S "dt = 0" --dt 0 --out out.h5
try $S "negative pressure" --p -1 --out out.h5
try $S "polydispersity 1.5" --width 1.5 --out out.h5
try $S "non-numeric N" --n many --out out.h5
try $S "unknown control" --control sideways --out out.h5
try $S "a %name% sequence in an argument" --n '5%value%' --out out.h5
try $S "a %name% sequence in a scene line" --scene placeholder.ini --out out.h5
try $S "unknown reference" --reference sideways --out out.h5
try $S "negative volume damping" --volume-damping -1 --out out.h5
try $S "NaN volume damping" --volume-damping nan --out out.h5
try $S "zero volume mass" --volume-mass-factor 0 --out out.h5
try $S "negative cell mass" --cell-mass-factor -1 --out out.h5
try $S "infinite cell drag" --cell-damping inf --out out.h5
try $S "mass reference -1" --mass-reference-n -1 --out out.h5
try $S "unknown quench" --volume-quench maybe --out out.h5
try $S "quench count 0" --volume-quench-count 0 --out out.h5
try $S "unknown arrest rate" --arrest-rate shear --out out.h5
try $S "unknown criterion" --arrest-criterion eventually --out out.h5
try $S "sustain time 0" --arrest-criterion sustained --sustain-time 0 --out out.h5
try $S "checkpoint every 0" --checkpoint-every 0 --out out.h5
try $S "threads 0" --threads 0 --out out.h5
try $S "scene: bad value" --scene bad_value.ini --out out.h5
try $S "scene: unknown key" --scene unknown_key.ini --out out.h5
try $S "scene: missing file" --scene missing.ini --out out.h5
try $S "resume: truncated HDF5" --resume truncated.h5 --out out.h5
try $S "resume: zeroed file" --resume zeros.h5 --out out.h5
try $S "resume: text file" --resume text.h5 --out out.h5
try $S "resume: missing file" --resume missing.h5 --out out.h5
try $S "resume with a model option" --resume good.h5 --mu-s 0.2 --out out.h5
try $S "resume: t_max below the run's" --resume good.h5 --t-max 10 --out out.h5
try $S "dt past the contact resolution (dt 1)" --n 100 --t-max 20 --dt 1 --out out.h5
try $S "blown-up run (p_a 1, dt 0.15)" --n 100 --t-max 2000 --dt 0.15 --p 1 --out out.h5
try $S "output in a missing folder" --n 100 --t-max 20 --out missing/dir/out.h5
P=postprocess
try $P "no subcommand"
try $P "unknown subcommand" frobnicate
try $P "a %name% sequence in an argument" ensemble --resamples '1%value%' --out out.tsv three.tsv
try $P "lognormal: not a number" lognormal --out out.tsv notnum.tsv
try $P "lognormal: NaN" lognormal --out out.tsv nan.tsv
try $P "lognormal: negative time" lognormal --out out.tsv negative.tsv
try $P "lognormal: empty input" lognormal --out out.tsv empty.tsv
try $P "lognormal: arrested = 3" lognormal --out out.tsv badflag.tsv
try $P "lognormal: CSV arrested = x" lognormal --out out.tsv bad.csv
try $P "lognormal: missing file" lognormal --out out.tsv missing.tsv
try $P "lognormal: all times equal" lognormal --out out.tsv equal.tsv
try $P "bootstrap: confidence 1.5" bootstrap --confidence 1.5 --out out.tsv negative.tsv
try $P "bootstrap: resamples 0" bootstrap --resamples 0 --out out.tsv three.tsv
try $P "ensemble: truncated run file" ensemble --out out.tsv truncated.h5
try $P "ensemble: zeroed file" ensemble --out out.tsv zeros.h5
try $P "ensemble: foreign table" ensemble --out out.tsv foreign.tsv
try $P "powerlaw: no tbar column" powerlaw --out out.tsv notbar.tsv
try $P "powerlaw: negative tbar" powerlaw --unweighted --out out.tsv negtbar.tsv
try $P "powerlaw: residuals sideways" powerlaw --residuals sideways --out out.tsv negtbar.tsv
try $P "powerlaw: fraction 2" powerlaw --min-arrested-fraction 2 --out out.tsv negtbar.tsv
try $P "output in a missing folder" lognormal --out missing/dir/out.tsv three.tsv
T=tabulate
try $T "unknown format" --format pdf --out out.tsv notbar.tsv
try $T "a %name% sequence in an argument" --format '%canonical_option%' --out out.tsv notbar.tsv
try $T "foreign table" --out out.tsv foreign.tsv
try $T "missing file" --out out.tsv missing.tsv
exit $status
