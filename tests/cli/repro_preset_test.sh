#!/usr/bin/env bash
# `make -C repro PRESET=...` (ctest ReproPreset.*): every run of the scale gets --preset, the
# outputs go to their own directory, and a run made through the Makefile records the preset
# and its time step (the scale's scene no longer shadows dt). One smoke run, N = 150.
# Usage: repro_preset_test.sh ROOT BIN
set -euo pipefail
root=$1 bin=$2
dir=$(mktemp -d /tmp/flowarrest_preset.XXXXXX)
trap 'rm -rf "$dir"' EXIT
fail() { echo "ReproPreset: FAILED: $*" >&2; exit 1; }
listing=$(make -s -C "$root/repro" SCALE=smoke PRESET=fast BIN="$bin" -n runs)
runs=$(grep -c 'run_one.sh' <<< "$listing") || fail "make -n lists no run"
with=$(grep 'run_one.sh' <<< "$listing" | grep -c -- '--preset fast') || true
[ "$runs" -eq "$with" ] || fail "$with of $runs runs get --preset fast"
under=$(grep 'run_one.sh' <<< "$listing" | grep -c 'run_one.sh [^ ]*/repro/out/smoke-fast/runs/') || true
[ "$runs" -eq "$under" ] || fail "$under of $runs runs write under repro/out/smoke-fast"
# One run through the Makefile's own rule, into a scratch OUT.
first=$(make -s -C "$root/repro" SCALE=smoke PRESET=fast OUT="$dir" print-runs | head -1)
make -s -C "$root/repro" SCALE=smoke PRESET=fast OUT="$dir" BIN="$bin" "$first" > /dev/null 2>&1 ||
    fail "the run $first failed"
header=$(head -1 "${first%.tsv}.series.tsv")
grep -q ' preset=fast ' <<< "$header" || fail "the run does not record preset=fast: $header"
grep -q ' dt=0.06 ' <<< "$header" || fail "the run's dt is not the preset's 0.06: $header"
grep -q -- '--preset fast' "$dir/runs/low/parameters" || fail "the parameter stamp lacks the preset"
echo "ReproPreset: passed ($runs runs listed with --preset fast; one run at dt 0.06)"
