#!/usr/bin/env bash
# Time to solution of two builds on the speed issue's two cases, one
# thread, whole runs interleaved (old, new, old, new, ...), each timed by
# the shell: the modern DBC case to t = 0.3 s and the paper's model at the
# physical c0 (d = 38 mm, res 4) to its end, 0.55 s.
#
#   scripts/compare_builds.sh OLD_WETBED NEW_WETBED [RUNS] [CASES]
#
# CASES is "physical modern" (both, the default) or one of them.
#
# Build the old commit beside the new one, e.g.
#   git worktree add ../before 6fb5b29 && (cd ../before && cargo build --release)
set -euo pipefail
old="$1"
new="$2"
runs="${3:-3}"
cases="${4:-physical modern}"
work="$(mktemp -d /tmp/wetbed-compare.XXXXXX)"
trap 'rm -rf "$work"' EXIT
physical=(--depth 0.038 --res 4 --walls penalty --c0 1484 --cfl 0.9 --eos morris --q1 0.1 --q2 0 --t-end 0.55)
modern=(--preset modern --depth 0.038 --res 10 --t-end 0.3)
TIMEFORMAT="%R s wall, %U s user, %S s sys"
for run in $(seq "$runs"); do
    for case in $cases; do
        for build in old new; do
            bin="${!build}"
            rm -rf "$work/out"
            case "$case" in
                physical) args=("${physical[@]}") ;;
                modern) args=("${modern[@]}") ;;
                *) echo "unknown case '$case' (physical or modern)" >&2; exit 2 ;;
            esac
            printf '%s %s run %s: ' "$case" "$build" "$run"
            { time RAYON_NUM_THREADS=1 "$bin" run "${args[@]}" --out "$work/out" > /dev/null 2>&1; } 2>&1
        done
    done
done
