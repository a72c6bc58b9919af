#!/usr/bin/env bash
# Writes the LIGGGHTS and LAMMPS inputs of the settle problem (issue 3) into directory $1.
# Both take -var nsteps N; the LAMMPS one also -var jkr 0|1 (JKR gamma = 0.33 J/m^2), the
# LIGGGHTS ones -var mur MU_R (default 0.15).
# Same problem as core/scenes/settle_scene.hpp: 31^3 spheres, d = 3 mm, rho = 2650, spacing
# 3.2 mm, x,y in [-0.048, 0.048], z in [0.0016, 0.0976]; box walls floor + 4 sides at +-0.05;
# E = 8.4e6, nu = 0.4, e = 0.2, mu_s = 0.6, mu_r = 0.15; g = 9.81; dt = 1e-5; no output in the run.
# Rolling: LIGGGHTS `cdt` (R* where EDEM uses R_i; same cost), LAMMPS `sds`.
# settle_dense_liggghts.in: the same problem from the jittered lattice of soilcal's --dense,
# read from settle_dense.data in the run directory (soilcal_bench_settle --dense --write-data).
set -euo pipefail
out=${1:?usage: write_settle_inputs.sh DIR}
mkdir -p "$out"

cat > "$out/settle_liggghts.in" <<'IN'
variable mur index 0.15
atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
units si
region domain block -0.05 0.05 -0.05 0.05 0.0 0.2 units box
create_box 1 domain
neighbor 0.0006 bin
neigh_modify delay 0
fix m1 all property/global youngsModulus peratomtype 8.4e6
fix m2 all property/global poissonsRatio peratomtype 0.4
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.2
fix m4 all property/global coefficientFriction peratomtypepair 1 0.6
fix m5 all property/global coefficientRollingFriction peratomtypepair 1 ${mur}
pair_style gran model hertz tangential history rolling_friction cdt
pair_coeff * *
timestep 1e-5
fix gravi all gravity 9.81 vector 0.0 0.0 -1.0
fix wz all wall/gran model hertz tangential history rolling_friction cdt primitive type 1 zplane 0.0
fix wx1 all wall/gran model hertz tangential history rolling_friction cdt primitive type 1 xplane -0.05
fix wx2 all wall/gran model hertz tangential history rolling_friction cdt primitive type 1 xplane 0.05
fix wy1 all wall/gran model hertz tangential history rolling_friction cdt primitive type 1 yplane -0.05
fix wy2 all wall/gran model hertz tangential history rolling_friction cdt primitive type 1 yplane 0.05
lattice sc 0.0032 origin 0.0 0.0 0.5
region lat block -0.0481 0.0481 -0.0481 0.0481 0.0015 0.0977 units box
create_atoms 1 region lat
set group all diameter 0.003 density 2650
fix integr all nve/sphere
compute cn all contact/atom
compute ncont all reduce sum c_cn
thermo_style custom step atoms c_ncont
thermo ${nsteps}
run ${nsteps}
IN

cat > "$out/settle_lammps.in" <<'IN'
units si
atom_style sphere
boundary f f f
newton off
comm_modify vel yes
region domain block -0.05 0.05 -0.05 0.05 0.0 0.2 units box
create_box 1 domain
neighbor 0.0006 bin
neigh_modify delay 0
lattice sc 0.0032 origin 0.0 0.0 0.5
region lat block -0.0481 0.0481 -0.0481 0.0481 0.0015 0.0977 units box
create_atoms 1 region lat
set type 1 diameter 0.003
set type 1 density 2650
variable normal string "hertz/material 8.4e6 0.2 0.4"
if "${jkr} == 1" then "variable normal string 'jkr 8.4e6 0.2 0.4 0.33'"
variable model string "${normal} damping tsuji tangential mindlin NULL 1.0 0.6 rolling sds 1.0e-3 0.0 0.15"
pair_style granular
pair_coeff * * ${model}
timestep 1e-5
fix grav all gravity 9.81 vector 0.0 0.0 -1.0
fix wz all wall/gran granular ${model} zplane 0.0 NULL
fix wx all wall/gran granular ${model} xplane -0.05 0.05
fix wy all wall/gran granular ${model} yplane -0.05 0.05
fix integr all nve/sphere
thermo ${nsteps}
run ${nsteps}
IN

# The dense variant: the box and the spheres from the data file instead of the lattice.
sed -e '/^region domain/d' -e 's/^create_box 1 domain/read_data settle_dense.data/' \
    -e '/^lattice/d' -e '/^region lat/d' -e '/^create_atoms/d' -e '/^set group/d' \
    "$out/settle_liggghts.in" > "$out/settle_dense_liggghts.in"
