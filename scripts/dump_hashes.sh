#!/usr/bin/env bash
# The sha256 of every dump of four short runs: the paper's model at the
# physical c0 with static and with dynamic h, and the modern preset with its
# predictor-corrector and in leap-frog form. Speed work that must not change
# the results compares the lists of two builds: the same lines, the same bits.
#
#   scripts/dump_hashes.sh WETBED_BINARY [THREADS]   > hashes.txt
#   diff before.txt after.txt && echo byte-identical
set -euo pipefail
bin="$1"
threads="${2:-1}"
work="$(mktemp -d /tmp/wetbed-dump-hashes.XXXXXX)"
trap 'rm -rf "$work"' EXIT

run() {
    local name="$1"
    shift
    if ! RAYON_NUM_THREADS="$threads" "$bin" run "$@" --out "$work/$name" \
        > "$work/$name.log" 2>&1; then
        cat "$work/$name.log" >&2
        exit 1
    fi
}
physical=(--depth 0.038 --res 4 --walls penalty --c0 1484 --cfl 0.9 --t-end 0.03 --dump-every 0.01)
run physical-static "${physical[@]}" --eos morris --q1 0.1 --q2 0
run physical-dynamic-h "${physical[@]}" --eos gruneisen --q1 1 --q2 1 --h dynamic
modern=(--preset modern --depth 0.038 --res 6 --t-end 0.05 --dump-every 0.025)
run modern-predictor-corrector "${modern[@]}"
run modern-leapfrog "${modern[@]}" --integrator leapfrog --cfl 0.2
cd "$work"
find . -path '*/dumps/*' -type f | sort | xargs sha256sum
