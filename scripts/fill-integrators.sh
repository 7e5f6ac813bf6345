#!/usr/bin/env bash
# Runs the full sand fill for every integrator with brute-force search, one run after the
# other (one core), and prints ns per particle-step from each summary.json.
# Usage: scripts/fill-integrators.sh [OUT_DIR] [SIZES...]   (default: out/integrators 706 4060)
# A size written N:STEPS runs only STEPS steps (brute force is O(N^2): 11350:2000).
set -euo pipefail
out=${1:-out/integrators}
shift || true
sizes=${*:-706 4060}
cargo build --release --quiet
for size in $sizes; do
  n=${size%%:*}
  steps=""
  [[ $size == *:* ]] && steps="--steps ${size##*:}"
  for integ in gear4 gear5 gear6 verlet; do
    dir="$out/$n-$integ"
    ./target/release/gbpm sandfill --particles "$n" --integrator "$integ" --search brute-force $steps --out "$dir" >/dev/null
    python3 - "$dir/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
print(f"{s['particles']:>6} {s['integrator'].split()[0]:>7} steps {s['steps']:>6}  {s['ns_per_particle_step']:8.1f} ns/particle-step"
      f"  bed {s['bed_height_m']*1e3:6.2f} mm  packing {s['packing_fraction']:.3f}  Z {s['mean_coordination']:.2f}"
      f"  KE peak {s['peak_kinetic_energy_j']:.2e} -> final {s['final_kinetic_energy_j']:.2e} J")
PY
  done
done
