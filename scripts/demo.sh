#!/usr/bin/env bash
# The README's main job. Until `simulate` exists (issue 3) this is the core benchmark on its
# standard scene (issue 2), at N = 1000 so that it finishes in well under a minute.
# Output: TSV on stdout; timings per part of the step on stderr.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/build.sh" >&2
build_dir="${FLOWARREST_BUILD_DIR:-$root/build}"
"$build_dir/bin/bench_core" --n 1000 --mu-s 0.5 "$@"
