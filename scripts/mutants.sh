#!/usr/bin/env bash
# Mutation testing with cargo-mutants: each mutant of a function that carries the method is
# built and run against the library's fast tests (the targets listed in .cargo/mutants.toml:
# the unit tests and the behaviour, Section 5 stability and planner tests; no doctests, no
# proptest volume). A mutant the tests do not catch is either a gap (write the test) or
# equivalent (list it in .cargo/mutants.toml's exclude_re, with its reason in
# mutants.equivalent.md).
#
#   scripts/mutants.sh --ci          # the fixed subset: control.rs check_reading and all of
#                                    # planner/roles.rs, 37 mutants; exits non-zero if any is
#                                    # missed or times out. About 2 minutes here (2 cores, a CI run
#                                    # alongside): a baseline build of about 75 s, then 2.4 s a
#                                    # mutant that builds (2.0 s build + 0.35 s tests, in the
#                                    # opt-level 1 `mutants` profile), 1.5 s one that does not.
#   scripts/mutants.sh               # every method function: roles.rs, control.rs check_reading,
#                                    # update_correction and air_leg, stability.rs
#                                    # pressure_centre (113 mutants, about 5 minutes, estimated from
#                                    # the per-mutant cost; 11 minutes measured at opt-level 2), then a
#                                    # sample of the whole crate (43 mutants, about 3 minutes).
#   MUTANTS_SEED=7 scripts/mutants.sh    # another sample
#
# cargo-mutants has no seeded random sample; the sample is one round-robin shard of the
# crate's mutants (every 100th, in source order, from an offset), the offset being
# MUTANTS_SEED mod 100 (default 20261213 -> shard 13/100, 43 of the 4307 mutants). The sample is
# a survey, not a gate: its missed mutants are reported, the exit status is that of the method
# functions.
#
# Each run copies the tree (and target/, so the dependencies are not rebuilt) to a temporary
# directory; the mutated sources never touch the checkout. The output goes to
# mutants.out-{ci,method,sample}/mutants.out/ (git-ignored): caught.txt, missed.txt, unviable.txt, timeout.txt and the logs.
# Installing cargo-mutants (`cargo install cargo-mutants --locked`, v27.1.0) took 3 min 13 s.
set -euo pipefail
cd "$(dirname "$0")/.."

if ! cargo mutants --version >/dev/null 2>&1; then
    cargo install cargo-mutants --locked
fi

# --jobs 1: one build at a time (two cores); --timeout bounds a mutant that loops.
common=(--jobs 1 --timeout 120 --copy-target true --no-shuffle --package hexapose)

ci=false
if [[ ${1:-} == --ci ]]; then
    ci=true
fi

if $ci; then
    start=$(date +%s)
    cargo mutants "${common[@]}" \
        --file src/control.rs --file src/planner/roles.rs \
        --re '::check_reading|planner/roles\.rs' \
        -o mutants.out-ci
    echo "mutants (ci subset): all caught in $(( $(date +%s) - start )) s"
    exit 0
fi

start=$(date +%s)
status=0
cargo mutants "${common[@]}" \
    --file src/planner/roles.rs --file src/control.rs --file src/stability.rs \
    --re 'planner/roles\.rs|::check_reading|::update_correction|::air_leg|pressure_centre' \
    -o mutants.out-method || status=$?
echo "mutants (method functions): exit $status in $(( $(date +%s) - start )) s"

seed=${MUTANTS_SEED:-20261213}
shard=$(( seed % 100 ))
start=$(date +%s)
cargo mutants "${common[@]}" --shard "$shard/100" --sharding round-robin \
    -o mutants.out-sample || echo "mutants (sample): some mutants missed, see mutants.out-sample/mutants.out/missed.txt"
echo "mutants (sample, shard $shard/100): $(( $(date +%s) - start )) s"
exit "$status"
