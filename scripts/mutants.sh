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
#   scripts/mutants.sh               # every mutant of the method functions (METHOD_RE below:
#                                    # Algorithm 1's judgement, the controller's IMU check, PI
#                                    # correction and air legs, the pressure centre and the
#                                    # support margin, the IK and its family choice, the period
#                                    # rule, the extremum refinement, the angular acceleration that
#                                    # feeds the margin's inertial term, the plan's sampler, the
#                                    # validation and the input checks), then a seeded random
#                                    # sample of SAMPLE_SIZE mutants of the method's modules.
#   MUTANTS_SEED=7 scripts/mutants.sh    # another sample
#   scripts/mutants.sh --sample      # the sample only
#
# cargo-mutants has no random sampling. The sample is drawn here: `cargo mutants --list` over
# the method's modules (kinematics, attitude, mapping, stability, planner, control, profile),
# each mutant given a key from a 32-bit linear congruential generator (Numerical Recipes'
# constants) seeded with MUTANTS_SEED (default 20261213), sorted by key, the first SAMPLE_SIZE
# (default 300) kept, and run as one anchored `--re` alternation of their exact names. The same
# seed on the same tree draws the same mutants. cargo-mutants 27.1.0 also runs every
# field-deletion mutant of the listed files whatever `--re` says (7 here), so they are left out
# of the draw and run with it. The sample is a survey, not a gate: its missed mutants are
# reported, the exit status is that of the method functions.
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

# A caught mutant fails a property test; shrinking its counterexample only costs time here.
export PROPTEST_MAX_SHRINK_ITERS=${PROPTEST_MAX_SHRINK_ITERS:-0}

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

# The functions that carry the method (regexes over the mutant names).
METHOD_FILES=(src/planner/roles.rs src/planner/certify.rs src/planner/certify_accel.rs
    src/planner/foot_ball.rs src/control.rs
    src/stability.rs src/kinematics.rs src/planner/timing.rs src/profile/period.rs src/planner/extrema.rs
    src/planner/plan.rs src/attitude.rs src/planner/validate.rs src/mapping.rs
    src/planner/targets.rs)
METHOD_RE='planner/roles\.rs|planner/certify\.rs|planner/certify_accel\.rs|planner/foot_ball\.rs'
METHOD_RE+='|::check_reading'
METHOD_RE+='|::update_correction|pressure_centre'
METHOD_RE+='|support_margin|Leg<T>::solve|Leg<T>::check_limits|Leg<T>::heel_direction'
METHOD_RE+='|Leg<T>::branch|unwrap_towards|Leg<T>::rates_at|Leg<T>::accelerations_at'
METHOD_RE+='|planner/timing\.rs|profile/period\.rs|planner/extrema\.rs|PosturePlan<T, N, P>::eval'
METHOD_RE+='|angular_acceleration|planner/validate\.rs|check_finite|MassProperties<T>::validate'
METHOD_RE+='|planner/targets\.rs'

status=0
if [[ ${1:-} != --sample ]]; then
    start=$(date +%s)
    file_args=()
    for f in "${METHOD_FILES[@]}"; do file_args+=(--file "$f"); done
    cargo mutants "${common[@]}" "${file_args[@]}" --re "$METHOD_RE" \
        -o mutants.out-method || status=$?
    echo "mutants (method functions): exit $status in $(( $(date +%s) - start )) s"
fi

# The seeded sample of the method's modules.
seed=${MUTANTS_SEED:-20261213}
size=${SAMPLE_SIZE:-300}
sample_files=(src/kinematics.rs src/attitude.rs src/mapping.rs src/stability.rs src/control.rs
    src/control/*.rs src/planner/*.rs src/profile/*.rs)
sample_args=()
for f in "${sample_files[@]}"; do sample_args+=(--file "$f"); done
mkdir -p mutants.out-sample
cargo mutants --list --no-shuffle --package hexapose "${sample_args[@]}" \
    > mutants.out-sample/pool.txt
grep -v ': delete field ' mutants.out-sample/pool.txt \
    | awk -v seed="$seed" 'BEGIN { s = seed % 4294967296 }
        { s = (1664525 * s + 1013904223) % 4294967296; printf "%010.0f\t%s\n", s, $0 }' \
    | LC_ALL=C sort | awk -v n="$size" -F '\t' 'NR <= n { print $2 }' > mutants.out-sample/drawn.txt
echo "mutants (sample): seed $seed, $(wc -l < mutants.out-sample/drawn.txt) of $(wc -l < mutants.out-sample/pool.txt) drawn"
# The drawn mutants run in three groups, each with the fast targets above plus the tests that
# state its modules' behaviour (those are too slow to link for every mutant of every module):
# the profiles; the controller; the kinematics, mapping, stability and planner.
group_files() {
    case $1 in
        profile) printf '%s\n' src/profile/*.rs ;;
        control) printf '%s\n' src/control.rs src/control/*.rs ;;
        planner) printf '%s\n' src/kinematics.rs src/attitude.rs src/mapping.rs src/stability.rs \
            src/planner/*.rs ;;
    esac
}
group_tests() {
    case $1 in
        profile) echo profiles compare_methods ;;
        control) echo control_abort control_adversarial control_clock control_faults sim_ideal ;;
        planner) echo foothold_search kinematics_laws fuzz_regressions levelling planner_laws \
            paper_section5_mapping input_refusals joint_zeros ;;
    esac
}
start=$(date +%s)
for group in profile control planner; do
    files=$(group_files "$group")
    names=$(grep -F -f <(printf '%s:\n' $files) mutants.out-sample/drawn.txt || true)
    [[ -n $names ]] || continue
    re="^($(sed 's/[][\.*+?(){}|^$]/\\&/g' <<<"$names" | paste -sd'|'))\$"
    args=()
    for f in $files; do args+=(--file "$f"); done
    for t in $(group_tests "$group"); do args+=("--cargo-test-arg=--test=$t"); done
    echo "mutants (sample, $group): $(wc -l <<<"$names") drawn"
    cargo mutants "${common[@]}" "${args[@]}" --re "$re" -o "mutants.out-sample/$group" \
        || echo "mutants (sample, $group): some missed, see mutants.out-sample/$group/mutants.out/missed.txt"
done
echo "mutants (sample, seed $seed): $(( $(date +%s) - start )) s"
exit "$status"
