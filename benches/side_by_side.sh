#!/bin/bash
# Times two builds of the event-driven probe at the same moment, one on each core, swapping
# cores every round, and prints the ratio of their rates per round and its median. Both
# runs see the same load from the host's other tenants (shared L3 and memory), which moves a
# single run by up to 2x; the ratio moves by a few per cent.
#
#   benches/side_by_side.sh K COLLISIONS ROUNDS BINARY_A BINARY_B
#
# BINARY_A and BINARY_B are builds of `cargo build --release -p granular-events --example
# collision_rate` (target/release/examples/collision_rate copied aside), run as
# `BINARY K COLLISIONS`; the figure is collisions per CPU second, B over A.
set -euo pipefail
if [ $# -ne 5 ]; then
  echo "usage: $0 K COLLISIONS ROUNDS BINARY_A BINARY_B" >&2
  exit 1
fi
k=$1; collisions=$2; rounds=$3; a=$4; b=$5
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
rate() { awk '/^collisions_per_cpu_second:/ {print $2}' "$1"; }
ratios=()
for r in $(seq "$rounds"); do
  if [ $((r % 2)) -eq 1 ]; then ca=0; cb=1; else ca=1; cb=0; fi
  taskset -c $ca "$a" "$k" "$collisions" > "$out/a" & pa=$!
  taskset -c $cb "$b" "$k" "$collisions" > "$out/b" & pb=$!
  wait $pa $pb
  ra=$(rate "$out/a"); rb=$(rate "$out/b")
  ratio=$(awk -v x="$rb" -v y="$ra" 'BEGIN {printf "%.3f", x / y}')
  echo "round $r: A $ra  B $rb  B/A $ratio"
  ratios+=("$ratio")
done
printf '%s\n' "${ratios[@]}" | sort -n | awk '{v[NR] = $1}
  END {printf "median B/A %.3f (min %.3f, max %.3f, %d rounds)\n", v[int((NR + 1) / 2)], v[1], v[NR], NR}'
