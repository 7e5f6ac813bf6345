#!/usr/bin/env bash
# Re-records every cross-code reference under reference/<code>/<case>/: the deck gbpm writes,
# the real program's outputs and a PROVENANCE file (program and version, exact command, date,
# gbpm commit). Needs liggghts, yade and lmp on PATH (apt-get install -y liggghts yade lammps).
# Usage: scripts/regen-reference.sh [CODE...]   (default: liggghts yade lammps)
#        CASES="chung-ooi/test3 ..." scripts/regen-reference.sh liggghts   (other cases)
# A case file with a sweep records one folder per point, named as the run (case.folder_name()).
set -euo pipefail
cd "$(dirname "$0")/.."
codes=${*:-liggghts yade lammps}
cases=${CASES:-two-sphere two-sphere-oblique sphere-wall sphere-wall-oblique cluster two-sphere-hertz sandfill-706 sandfill-4060 sphere-mesh-face sphere-mesh-edge sphere-mesh-vertex sphere-mesh-roll rotating-drum sphere-turntable}
cargo build --release --quiet
commit=$(git rev-parse HEAD)
dirty=$(git status --porcelain --untracked-files=no | grep -q . && echo " (with uncommitted changes)" || true)
# The Gear-versus-Verlet convergence test also needs LIGGGHTS at 2x and 4x the time step.
runs() {
  if [ "$1" = lammps ] && [ -z "${CASES:-}" ]; then
    # LAMMPS has no mesh walls and gbpm writes no LAMMPS insertion: the other cases.
    for case in two-sphere two-sphere-oblique sphere-wall sphere-wall-oblique cluster \
      two-sphere-hertz two-materials sphere-cylinder sphere-moving-plate periodic-box \
      hooke-damped-oblique hertz-oblique hertz-oblique-damped \
      sandfill-706 sandfill-4060; do echo "$case 1 $case"; done
    return
  fi
  for case in $cases; do echo "$case 1 $case"; done
  if [ "$1" = liggghts ] && [ -z "${CASES:-}" ]; then
    # A cylinder (YADE has no cylinder wall) and a moving plate (YADE: moving planes not
    # written).
    echo "sphere-cylinder 1 sphere-cylinder"
    echo "sphere-moving-plate 1 sphere-moving-plate"
    # A box periodic along x and y (YADE's periodic cell not written).
    echo "periodic-box 1 periodic-box"
    # Insertion and outlets (YADE's: CASES="hopper hopper-short rotating-drum-short").
    echo "hopper 1 hopper"
    echo "silo 1 silo"
    for case in two-sphere sphere-wall; do
      for k in 2 4; do echo "$case $k $case-dt${k}x"; done
    done
  fi
}
for code in $codes; do
  version=$(dpkg-query -W -f '${Package} ${Version}' "$code" 2>/dev/null || echo "$code (version unknown)")
  runs "$code" | while read -r case k name; do
    work=$(mktemp -d)
    ./target/release/gbpm compare "$case" --code "$code" --dt-scale "$k" --out "$work" > "$work/compare.txt" || true
    for run in "$work"/*/"$code"; do
      name=$(basename "$(dirname "$run")")
      dest="reference/$code/$name"
      rm -rf "$dest"
      mkdir -p "$dest"
      cp "$run"/* "$dest/"
      cp "$work/compare.txt" "$dest/compare-at-recording.txt"
      case $code in
        liggghts) cmd="liggghts -in deck.in -log log.liggghts" ;;
        yade) cmd="yade -n -j1 -x script.py" ;;
        lammps) cmd="lmp -in deck.in -log log.lammps -screen none" ;;
      esac
      cat > "$dest/PROVENANCE" <<TXT
program: $version
command: $cmd   (run in this directory; the deck is \`gbpm compare $case --code $code --dt-scale $k\`'s)
date: $(date -u +%Y-%m-%dT%H:%M:%SZ)
gbpm commit: $commit$dirty
machine: $(nproc) cores, $(uname -m), $(. /etc/os-release && echo "$PRETTY_NAME")
TXT
      echo "recorded $dest"
    done
    rm -rf "$work"
  done
done
