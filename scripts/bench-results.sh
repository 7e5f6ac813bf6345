#!/usr/bin/env bash
# The runs behind docs/results.md (the README's speed table), in one go (about 2 hours on 2 cores).
# Usage: scripts/bench-results.sh [OUT]   (default out/results)
# A: the chapter's figures 7.6-7.8 (every structure, Gear-5, one thread) against LIGGGHTS and
#    YADE; brute force capped at 4000 steps (O(N^2): a full fill at 11350 takes ~40 min).
# B: the speed target: velocity Verlet + verlet-list-cells, full fills, against LIGGGHTS.
# C: two threads against one: 11350 over the full fill, 1e5 over 20000 steps (0.2 s: the fall
#    and the impact of the lower half of the column).
# D: the cost curve from 706 to 1e6 particles (1000 steps), Gear-5, both list structures.
# E: Gear-5 + verlet-list-cells, full fills, against LIGGGHTS and LAMMPS (one process each).
# F, G, H, I: issue 23's yardstick in one invocation per size: Gear-5 and velocity Verlet on 1
#    and 2 threads, LIGGGHTS and LAMMPS on 1 and 2 MPI ranks; 11350 over the full fill, 1e5 over
#    20000 steps (threads only), 1e6 over 200 steps (Gear-5 + neighbourhood grid: memory).
#    F (2026-12-18), G and H (2026-12-22) are these three commands at three commits; I (the
#    README's) the same with --rounds 3, each configuration reported by its median round.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/results}
cargo build --release
gbpm=target/release/gbpm
$gbpm bench --sizes 706,4060,11350 --search all --integrator gear5 --brute-force-steps 4000 \
  --against liggghts,yade --out "$out/A-figures"
$gbpm bench --sizes 706,4060,11350 --search verlet-list-cells --integrator verlet \
  --against liggghts --out "$out/B-speed"
for t in 1 2; do
  $gbpm bench --sizes 11350 --search verlet-list-cells --integrator verlet \
    --threads $t --out "$out/C-threads-$t-11350"
  $gbpm bench --sizes 100000 --search verlet-list-cells --integrator verlet --steps 20000 \
    --threads $t --out "$out/C-threads-$t-100000"
done
$gbpm bench --sizes 706,4060,11350,100000,1000000 --search verlet-list-cells,neighbourhood-grid \
  --integrator gear5 --steps 1000 --out "$out/D-scaling"
$gbpm bench --sizes 706,4060,11350 --search verlet-list-cells --integrator gear5 \
  --against liggghts,lammps --out "$out/E-lammps"
$gbpm bench --sizes 11350 --search verlet-list-cells --integrator gear5,verlet \
  --thread-counts 1,2 --against liggghts,lammps --rounds 3 --out "$out/I-11350"
$gbpm bench --sizes 100000 --search verlet-list-cells --integrator gear5,verlet \
  --thread-counts 1,2 --steps 20000 --rounds 3 --out "$out/I-100000"
$gbpm bench --sizes 1000000 --search neighbourhood-grid --integrator gear5 --steps 200 \
  --rounds 3 --out "$out/I-1000000"
