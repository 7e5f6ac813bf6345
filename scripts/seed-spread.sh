#!/usr/bin/env bash
# Measures the seed-to-seed spread of a fill's statistics (the sand fill at N particles, default
# 706, or the case CASE) in gbpm and the reference codes CODES (default "liggghts yade"): every
# code re-runs the fill with jitter seeds 1..S (default 5). Writes OUT/values.csv
# (code,seed,metric,value) and OUT/spread.md (mean, relative standard deviation over all
# runs, and the tolerance 3 sqrt(2) sigma used by `gbpm compare`).
# SEED_FIELD names the seed a case varies when it is not its lattice's (`insert.0.seed` for a
# case filled by insertion).
# Usage: [CODES=...] [SEED_FIELD=...] scripts/seed-spread.sh [OUT] [N] [S] [CASE]
#   (default reference/seed-spread-706 706 5 sandfill-N)
set -euo pipefail
out=${1:-reference/seed-spread-706}
n=${2:-706}
seeds=${3:-5}
case=${4:-sandfill-$n}
codes=${CODES:-liggghts yade}
mkdir -p "$out"
cargo build --release --quiet
work=$(mktemp -d)
echo "code,seed,metric,value" > "$out/values.csv"
for seed in $(seq 1 "$seeds"); do
  for code in $codes; do
    if [ -n "${SEED_FIELD:-}" ]; then seeding=(--set "$SEED_FIELD=$seed"); else seeding=(--seed "$seed"); fi
    ./target/release/gbpm compare "$case" --code "$code" "${seeding[@]}" --out "$work/$code-$seed" >/dev/null || true
    python3 - "$work/$code-$seed/compare.csv" "$code" "$seed" "${codes%% *}" >> "$out/values.csv" <<'PY'
import csv, sys
path, code, seed = sys.argv[1:4]
for row in csv.DictReader(open(path)):
    if "report" in row["tolerance"]:
        continue
    row["metric"] = row["metric"].split(" vs ")[0]
    if code == sys.argv[4]:
        print(f"gbpm,{seed},\"{row['metric']}\",{row['gbpm']}")
    print(f"{code},{seed},\"{row['metric']}\",{row['reference']}")
PY
  done
done
python3 - "$out/values.csv" "$case" "$seeds" "$codes" > "$out/spread.md" <<'PY'
import csv, math, statistics, sys
from collections import defaultdict
path, case, seeds, codes = sys.argv[1:]
codes = codes.split()
values = defaultdict(list)
for row in csv.DictReader(open(path)):
    values[row["metric"]].append((row["code"], float(row["value"])))
print(f"# Seed spread of {case} ({seeds} jitter seeds per code)\n")
print("Made by `scripts/seed-spread.sh`. sigma: relative standard deviation over all runs of all")
print("codes; tolerance: 3 sqrt(2) sigma (the difference of two independent runs has standard")
print("deviation sqrt(2) sigma).\n")
names = {"liggghts": "LIGGGHTS", "yade": "YADE", "lammps": "LAMMPS"}
print("| metric | mean | gbpm sigma | " + " | ".join(f"{names.get(c, c)} sigma" for c in codes) + " | all sigma | tolerance |")
print("|---|---|---|" + "---|" * len(codes) + "---|---|")
for metric, rows in values.items():
    allv = [v for _, v in rows]
    mean = statistics.mean(allv)
    rel = lambda vs: statistics.stdev(vs) / abs(mean) if len(vs) > 1 else float("nan")
    per = {c: rel([v for cc, v in rows if cc == c]) for c in ["gbpm"] + codes}
    s = rel(allv)
    cols = " | ".join(f"{per[c]:.3g}" for c in ["gbpm"] + codes)
    print(f"| {metric} | {mean:.6g} | {cols} | {s:.3g} | {3*math.sqrt(2)*s:.3g} |")
PY
cat "$out/spread.md"
rm -rf "$work"
