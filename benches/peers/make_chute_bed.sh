#!/usr/bin/env bash
# Makes the bed of the chute scene: 44 800 spheres (d = 1, ρ = 1) poured into a 39.6 × 39.6
# base periodic in x and y and settled on the floor z = 0 by the `settle` example, written
# as a LAMMPS data file (atom_style sphere, box height 60) that both the `chute` example
# and LAMMPS (`read_data`, benches/peers/lammps.sh) read.
#
#   benches/peers/make_chute_bed.sh [FILE]     (default out/chute_bed/chute.data)
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
data="${1:-$root/out/chute_bed/chute.data}"
mkdir -p "$(dirname "$data")"
cd "$root"
cargo run --release --quiet --example settle -- --particles 44800 --base 39.6 --periodic \
  --t-end 8 --snapshots 1 --box-height 60 --lammps-data "$data" --out "$(dirname "$data")"
