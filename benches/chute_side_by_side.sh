#!/bin/bash
# Times two builds of the soft-sphere chute at the same moment, one on each core, swapping
# cores every round, and prints per round the ratio of their rates (particle-steps per CPU
# second, and per wall second) and the medians. Both runs see the same load from the host's
# other tenants (shared L3 and memory), so the ratio moves far less than a single run.
#
#   benches/chute_side_by_side.sh DATA STEPS ROUNDS BINARY_A BINARY_B
#
# BINARY_A and BINARY_B are builds of `cargo build --release --example chute`
# (target/release/examples/chute copied aside), run as
# `BINARY --data DATA --steps STEPS --out DIR`; the figure is B over A.
set -euo pipefail
if [ $# -ne 5 ]; then
  echo "usage: $0 DATA STEPS ROUNDS BINARY_A BINARY_B" >&2
  exit 1
fi
data=$1; steps=$2; rounds=$3; a=$4; b=$5
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
field() { awk -v k="$1:" '$1 == k {print $2}' "$2"; }
ratio() { awk -v x="$1" -v y="$2" 'BEGIN {printf "%.3f", x / y}'; }
median() {
  sort -n | awk '{v[NR] = $1}
    END {m = (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2;
         printf "%.3f (min %.3f, max %.3f, %d rounds)", m, v[1], v[NR], NR}'
}
cpu=(); wall=()
for r in $(seq "$rounds"); do
  if [ $((r % 2)) -eq 1 ]; then ca=0; cb=1; else ca=1; cb=0; fi
  taskset -c $ca "$a" --data "$data" --steps "$steps" --out "$out/a" > "$out/a.txt" & pa=$!
  taskset -c $cb "$b" --data "$data" --steps "$steps" --out "$out/b" > "$out/b.txt" & pb=$!
  wait $pa $pb
  ca_=$(field particle_steps_per_cpu_second "$out/a.txt")
  cb_=$(field particle_steps_per_cpu_second "$out/b.txt")
  wa=$(field particle_steps_per_second "$out/a.txt")
  wb=$(field particle_steps_per_second "$out/b.txt")
  rc=$(ratio "$cb_" "$ca_"); rw=$(ratio "$wb" "$wa")
  echo "round $r (A on core $ca): A $ca_  B $cb_ per CPU s  B/A $rc  (wall B/A $rw)"
  cpu+=("$rc"); wall+=("$rw")
done
echo "median B/A per CPU second $(printf '%s\n' "${cpu[@]}" | median)"
echo "median B/A per wall second $(printf '%s\n' "${wall[@]}" | median)"
