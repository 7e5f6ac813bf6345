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
# The fast tier (docs/tests.md, `cargo test-fast`): unit tests, the core's tests (collisions
# against closed forms, the law table's bits, the integrators' closed forms, Mindlin's
# tangential period, insertion and outlets, periodic boxes, the searches) and the scene's (the
# contact law's properties, the case files' closed forms, bad input, limits).
fast=(--lib --test core --test scene)
cargo mutants --file "$file" --profile mutants --shard "$shard" --no-shuffle \
  -o mutants.out -- "${fast[@]}"
