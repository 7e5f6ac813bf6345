#!/usr/bin/env bash
# Mutation testing of one module with the fast tests: every mutant cargo-mutants makes of FILE
# (an operator swapped, a function's body replaced by a default) must make a test fail.
#
#   scripts/mutants.sh FILE [SHARD]      e.g. scripts/mutants.sh src/contact/law.rs 0/6
#
# SHARD k/n runs every n-th mutant from the k-th (round-robin), so a module's mutants can be
# run in slices of a few minutes each. Results: mutants.out/ (caught.txt, missed.txt,
# unviable.txt, timeout.txt). The score and the survivors' analysis live in docs/mutants.md.
# Needs `cargo install cargo-mutants`.
set -euo pipefail
cd "$(dirname "$0")/.."
file=${1:?usage: scripts/mutants.sh FILE [SHARD]}
shard=${2:-0/1}
command -v cargo-mutants >/dev/null || { echo "cargo install cargo-mutants first"; exit 2; }
# The fast tests that exercise the core: unit tests, collisions against closed forms, the
# contact law's properties, the case files' closed forms, the law table's bits, the
# integrators' closed forms, Mindlin's tangential period, insertion and outlets (the only
# callers of an integrator's renumbering) and periodic boxes (the only nearest images).
fast=(--lib --test contact_collisions --test properties --test case_files
  --test a_table_of_laws_gives_the_one_laws_bits --test gear_predictor_corrector
  --test verlet_time_reversal_and_energy --test mindlin_oscillation --test flow
  --test periodic)
cargo mutants --file "$file" --profile mutants --shard "$shard" --timeout 180 --no-shuffle \
  -o mutants.out -- "${fast[@]}"
