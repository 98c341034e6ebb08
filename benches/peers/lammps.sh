#!/usr/bin/env bash
# Side-by-side peer: the LAMMPS chute scene with LAMMPS and with granular-soft, one core each.
#
#   benches/peers/lammps.sh [STEPS]        (default 5000)
#
# Scene: out/chute_bed/chute.data, made by make_chute_bed.sh beside this script when absent
# (44 800 spheres, d = 1, ρ = 1, settled on a floor at z = 0
# in a 39.6 × 39.6 × 60 box periodic in x and y); pair_style gran/hooke/history with
# k_n = 2000, k_t = NULL (2/7 k_n), γ_n = 50, γ_t = NULL (γ_n/2, unused with dampflag 0),
# μ = 0.5, dampflag 0; the same law for a wall/gran floor at z = 0; fix nve/sphere;
# dt = 0.001; gravity 1 tilted 26° from −z towards +x (fix gravity 1.0 chute 26.0);
# neighbor 0.2 bin. Prints both particle-steps per second, `ratio: X` (granular-soft over
# LAMMPS) and the kinetic energy per particle of both at the end (the flow is chaotic: they
# agree statistically, not digit by digit).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
data="$root/out/chute_bed/chute.data"
steps="${1:-5000}"
if [ ! -f "$data" ]; then
    echo "lammps.sh: making the settled bed with the settle example" >&2
    "$here/make_chute_bed.sh" "$data"
fi

if ! command -v lmp > /dev/null; then
    echo "lammps.sh: installing the Debian lammps package" >&2
    if [ "$(id -u)" -eq 0 ]; then apt-get install -y lammps > /dev/null; else sudo apt-get install -y lammps > /dev/null; fi
fi

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cat > "$work/in.chute" <<LMP
units           lj
atom_style      sphere
boundary        p p fm
newton          off
comm_modify     vel yes
read_data       $data
pair_style      gran/hooke/history 2000.0 NULL 50.0 NULL 0.5 0
pair_coeff      * *
neighbor        0.2 bin
neigh_modify    delay 0
timestep        0.001
fix             1 all nve/sphere
fix             2 all gravity 1.0 chute 26.0
fix             3 all wall/gran hooke/history 2000.0 NULL 50.0 NULL 0.5 0 zplane 0.0 NULL
thermo_style    custom step atoms ke
thermo          $steps
run             $steps
LMP

echo "building granular-soft's chute example" >&2
(cd "$root" && cargo build --release --quiet --example chute)

echo "running LAMMPS ($steps steps, serial)" >&2
(cd "$work" && OMP_NUM_THREADS=1 lmp -in in.chute -log none > lammps.out)
lmp_loop=$(awk '/^Loop time of/ {print $4}' "$work/lammps.out")
lmp_atoms=$(awk '/^Loop time of/ {print $(NF-1)}' "$work/lammps.out")
# LAMMPS normalises thermo output by the atom count in lj units: ke is per particle.
lmp_ke=$(awk -v s="$steps" '$1 == s && NF == 3 {print $3}' "$work/lammps.out" | tail -1)
lmp_rate=$(awk -v n="$lmp_atoms" -v s="$steps" -v t="$lmp_loop" 'BEGIN {printf "%.4g", n * s / t}')
# LAMMPS reports the share of the loop it was on a CPU ("46.4% CPU use"): its CPU time.
lmp_cpu_share=$(awk '/% CPU use/ {sub("%", "", $1); print $1}' "$work/lammps.out")
lmp_cpu_rate=$(awk -v r="$lmp_rate" -v c="$lmp_cpu_share" 'BEGIN {printf "%.4g", r * 100 / c}')

echo "running granular-soft ($steps steps, one thread)" >&2
"$root/target/release/examples/chute" --data "$data" --steps "$steps" --out "$work/out" > "$work/soft.out"
soft_rate=$(awk -F': ' '/^particle_steps_per_second/ {print $2}' "$work/soft.out")
soft_ke=$(awk -F': ' '/^kinetic_energy_per_particle/ {print $2}' "$work/soft.out")
soft_cpu_rate=$(awk -F': ' '/^particle_steps_per_cpu_second/ {print $2}' "$work/soft.out")

echo "particles: $lmp_atoms"
echo "steps: $steps"
echo "lammps_seconds: $lmp_loop"
echo "lammps_particle_steps_per_second: $lmp_rate"
echo "soft_seconds: $(awk -F': ' '/^seconds/ {print $2}' "$work/soft.out")"
echo "soft_particle_steps_per_second: $soft_rate"
echo "ratio: $(awk -v a="$soft_rate" -v b="$lmp_rate" 'BEGIN {printf "%.3f", a / b}')"
# On a shared machine the wall-clock ratio also measures how busy the machine was during each
# half; per CPU second is the fairer comparison of the codes.
echo "lammps_particle_steps_per_cpu_second: $lmp_cpu_rate"
echo "soft_particle_steps_per_cpu_second: $soft_cpu_rate"
echo "cpu_ratio: $(awk -v a="$soft_cpu_rate" -v b="$lmp_cpu_rate" 'BEGIN {printf "%.3f", a / b}')"
echo "lammps_kinetic_energy_per_particle: $lmp_ke"
echo "soft_kinetic_energy_per_particle: $soft_ke"
