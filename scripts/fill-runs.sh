#!/usr/bin/env bash
# Runs the sand fill for every size x integrator x search, one run after the other (one core),
# and prints the headline numbers of each summary.json.
# Usage: scripts/fill-runs.sh OUT "SIZES" "INTEGRATORS" "SEARCHES"
#   e.g. scripts/fill-runs.sh out/integrators "706 4060 11350:2000" "gear4 gear5 gear6 verlet" brute-force
#        scripts/fill-runs.sh out/searches "706 4060 11350" gear5 "verlet-list verlet-list-cells linked-cells neighbourhood-grid"
# A size written N:STEPS runs only STEPS steps (brute force is O(N^2)).
set -euo pipefail
out=$1 sizes=$2 integrators=$3 searches=$4
cargo build --release --quiet
for size in $sizes; do
  n=${size%%:*}
  steps=()
  [[ $size == *:* ]] && steps=(--steps "${size##*:}")
  for integ in $integrators; do
    for search in $searches; do
      dir="$out/$n-$integ-$search"
      ./target/release/gbpm sandfill --particles "$n" --integrator "$integ" --search "$search" "${steps[@]}" --out "$dir" >/dev/null
      python3 - "$dir/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
n = s['particles']
print(f"{n:>6} {s['integrator'].split()[0]:>7} {s['search']:>18} steps {s['steps']:>6} {s['ns_per_particle_step']:8.1f} ns/particle-step"
      f"  search {s['search_bytes']/n:6.1f} B/particle  bed {s['bed_height_m']*1e3:6.2f} mm  packing {s['packing_fraction']:.3f}"
      f"  Z {s['mean_coordination']:.2f}  KE peak {s['peak_kinetic_energy_j']:.2e} -> final {s['final_kinetic_energy_j']:.2e} J")
PY
    done
  done
done
