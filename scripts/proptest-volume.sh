#!/usr/bin/env bash
# The law tests at volume: every proptest in tests/kinematics_laws.rs,
# tests/profiles.rs and tests/planner_laws.rs with PROPTEST_CASES cases (default 20000).
#
#   scripts/proptest-volume.sh          # 20000 cases: kinematics and profile laws 20000 each,
#                                       # the planner laws PROPTEST_CASES/20 = 1000 plans each
#   scripts/proptest-volume.sh 100000   # longer
#
# It reuses the `cargo test` build (the test profile is optimised, opt-level 2), so after a
# plain `cargo test` it compiles nothing new. A failure prints the shrunk case, and proptest
# stores its seed in tests/*.proptest-regressions; commit that file so the case is replayed by
# every later `cargo test`.
set -euo pipefail
cd "$(dirname "$0")/.."
cases=${1:-20000}
echo "PROPTEST_CASES=$cases"
start=$(date +%s)
PROPTEST_CASES=$cases cargo test --test kinematics_laws --test profiles --test planner_laws \
    --test certified_limits --test pose_planning
echo "proptest volume: $cases cases in $(( $(date +%s) - start )) s"
