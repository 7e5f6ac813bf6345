#!/usr/bin/env bash
# Kill-and-resume soak: a sand fill with checkpoints is killed with SIGKILL at random moments
# KILLS times, resumed after each kill, and must end with a state.csv byte-identical to the
# fill that ran through. After every kill each file in the directory must be whole.
#
#   scripts/kill-resume-soak.sh [KILLS] [PARTICLES] [STEPS]      (defaults: 20 2000 20000)
#
# The smaller version runs in `cargo test` (tests/run/interruption.rs). Needs a release build.
set -euo pipefail
cd "$(dirname "$0")/.."
KILLS=${1:-20}
N=${2:-2000}
STEPS=${3:-20000}
EVERY=$((STEPS / 40))
cargo build --release -q
GBPM=target/release/gbpm
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT

# 20 g, so that the fill piles up (contacts and springs) within the run.
$GBPM scenario --print-default \
  | sed -e "s/^count = .*/count = $N/" -e "s/^gravity = .*/gravity = 196.2/" >"$WORK/fill.toml"
run() { $GBPM sandfill --config "$WORK/fill.toml" --steps "$STEPS" "$@" >/dev/null; }

start=$(date +%s.%N)
run --out "$WORK/straight"
through=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.3f", b - a }')
echo "uninterrupted: $STEPS steps of $N spheres in $through s"

check_whole() {
  local d=$1
  [ -z "$(tail -c1 "$d/trace.csv")" ] || { echo "FAIL: trace.csv ends mid-row"; exit 1; }
  awk -F, 'NR == 1 { n = NF } NF != n { bad = 1 } END { exit bad }' "$d/trace.csv" \
    || { echo "FAIL: trace.csv has a cut row"; exit 1; }
}

kills=0
resumes=0
while :; do
  if [ -f "$WORK/killed/checkpoint.gbpm" ]; then
    cmd=($GBPM resume "$WORK/killed")
    resumes=$((resumes + 1))
  else
    cmd=($GBPM sandfill --config "$WORK/fill.toml" --steps "$STEPS" --checkpoint-every "$EVERY"
      --replace --out "$WORK/killed")
  fi
  "${cmd[@]}" >/dev/null 2>&1 &
  pid=$!
  if [ "$kills" -lt "$KILLS" ]; then
    # A random moment within the uninterrupted run's duration.
    sleep "$(awk -v t="$through" -v r="$RANDOM" 'BEGIN { printf "%.3f", t * r / 32767 }')"
    kill -KILL "$pid" 2>/dev/null && kills=$((kills + 1))
  fi
  if { wait "$pid"; } 2>/dev/null; then break; fi
  [ -d "$WORK/killed" ] && [ -f "$WORK/killed/trace.csv" ] && check_whole "$WORK/killed"
done

if cmp -s "$WORK/killed/state.csv" "$WORK/straight/state.csv"; then
  echo "PASS: $kills kills, $resumes resumes from checkpoints; state.csv identical"
else
  echo "FAIL: state.csv after $kills kills and $resumes resumes differs"
  exit 1
fi
