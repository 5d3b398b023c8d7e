#!/bin/sh
# Builds the seed corpora of the fuzz targets from the project's real files:
# the SPHERIC profiles (reference/data/spheric-test5/*.dat), the DualSPHysics
# fixture (postproc/tests/fixtures/dualsphysics/), small CSV lattices and a
# few case TOMLs. csv_dump and spheric_profile read their first byte as a
# selector (the reader variant, the archive file name), so seeds carry one.
set -eu
cd "$(dirname "$0")"
root=..
mkdir -p corpus/csv_dump corpus/spheric_profile corpus/case_toml

# A 3 x 2 lattice, in the layout each csv_dump selector reads.
lattice() { # $1 = separator
  printf 'id%sx%sy%svx%svy%sp%srho%skind\n' "$1" "$1" "$1" "$1" "$1" "$1" "$1"
  for i in 0 1 2; do for j in 0 1; do
    printf '%d%s0.4%d25%s0.00%d5%s0.1%s-0.2%s15.5%s1000.5%s0\n' \
      $((i * 2 + j)) "$1" "$i" "$1" $((j * 5 + 2)) "$1" "$1" "$1" "$1" "$1"
  done; done
}
{ printf '\000'; lattice ,; } > corpus/csv_dump/plain-comma
{ printf '\000'; lattice '	'; } > corpus/csv_dump/plain-tab
{ printf '\001'; lattice ,; } > corpus/csv_dump/id-kind
{ printf '\002'; lattice ';'; } > corpus/csv_dump/semicolon
{ printf '\003'; head -n 40 "$root/postproc/tests/fixtures/dualsphysics/partfluid_0005.csv"; } \
  > corpus/csv_dump/dualsphysics-head
{ printf '\000'; cat "$root/reference/data/spheric-test5/d38_1.dat"; } > corpus/csv_dump/spheric-as-csv

# Archive index of d38_k is 6 + k (the checksum list's order: d18_1..d18_7, d38_1..d38_8).
for k in 1 2 3 4 5 6 7 8; do
  { printf "\\$(printf '%03o' $((6 + k)))"; cat "$root/reference/data/spheric-test5/d38_$k.dat"; } \
    > "corpus/spheric_profile/d38_$k"
done
{ printf '\017'; head -n 5 "$root/reference/data/spheric-test5/d38_2.dat"; } > corpus/spheric_profile/unnamed

: > corpus/case_toml/empty
printf 'depth = 0.038\nres = 3\nc0 = 12.1\nt_end = 0.18\ndump_every = 0.0\n' > corpus/case_toml/tiny
cat > corpus/case_toml/every-field <<'TOML'
depth = 0.038
res = 4
dp = 0.0095
eos = "morris"
q1 = 0.1
q2 = 0.0
h = "dynamic"
walls = "penalty"
wall_scale = 1.0
c0 = 12.1
cfl = 0.3
integrator = "leapfrog"
t_end = 0.55
dump_every = 0.05
at = [0.113, 0.176, 0.238, 0.3, 0.363, 0.425, 0.488, 0.55]
vtk = false
momentum = "squared-density"
h_factor = "printed"
e0 = 307200.0
density_bound = 0.3
TOML
printf 'eos = "tait"\nq1 = 1.0\nq2 = 1.0\nh = "static"\nwalls = "dbc"\n' > corpus/case_toml/tait-dbc
printf 'eos = "linear-polynomial"\nintegrator = "symplectic-euler"\nat = []\n' > corpus/case_toml/linear
