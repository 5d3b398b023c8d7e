#!/usr/bin/env bash
# Side by side: `wetbed bench post` against scipy (Delaunay + griddata linear)
# on identical input. scipy comes from PyPI into a throw-away venv under /tmp.
#
#   scripts/bench_post_scipy.sh [THREADS]
#
# Prints both JSON results and the ratio scipy / wetbed.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(dirname "$here")"
threads="${1:-1}"
venv="${WETBED_SCIPY_VENV:-/tmp/wetbed-scipy-venv}"
work="$(mktemp -d /tmp/wetbed-bench-post.XXXXXX)"
trap 'rm -rf "$work"' EXIT

if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
    "$venv/bin/pip" install --quiet numpy scipy
fi
cargo build --release --quiet --manifest-path "$root/Cargo.toml" --bin wetbed
wetbed="$root/target/release/wetbed"

"$wetbed" bench post --threads "$threads" --json --points "$work/points.csv" > "$work/wetbed.json"
"$venv/bin/python" "$here/bench_post_scipy.py" "$work/points.csv" > "$work/scipy.json"

echo "wetbed: $(cat "$work/wetbed.json")"
echo "scipy:  $(cat "$work/scipy.json")"
"$venv/bin/python" - "$work/wetbed.json" "$work/scipy.json" <<'PY'
import json, sys
w = json.load(open(sys.argv[1]))
s = json.load(open(sys.argv[2]))
ours = w["ms_per_snapshot"]
print(f"wetbed ({w['threads']} thread(s), ARC + dummies + Delaunay + 5 fields): {ours:.1f} ms")
print(f"scipy Delaunay + griddata (linear, 5 fields): {s['delaunay_griddata_ms']:.1f} ms -> {s['delaunay_griddata_ms'] / ours:.1f}x")
print(f"scipy LinearNDInterpolator on one Delaunay:    {s['interpolator_ms']:.1f} ms -> {s['interpolator_ms'] / ours:.1f}x")
PY
