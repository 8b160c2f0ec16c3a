#!/usr/bin/env bash
# Runs every fuzz target for a fixed time and prints, per target, the inputs tried and whether a
# crash was found. Exits non-zero when any target crashed, ran no input, or could not be built.
#
#   fuzz/run.sh                 # 30 s per target (what CI runs)
#   fuzz/run.sh 600             # 10 minutes per target
#   fuzz/run.sh 3600 planner    # one hour, one target
#
# Needs cargo-fuzz (`cargo install cargo-fuzz --locked`) and the nightly toolchain, or failing
# that the stable one, whose unstable flags it unlocks with RUSTC_BOOTSTRAP=1. Each run
# starts from the committed seeds in fuzz/corpus/<target>/ (so what a run starts from is fixed)
# and writes the inputs it discovers to fuzz/corpus-work/<target>/ (git-ignored, emptied at the
# start unless FUZZ_KEEP_CORPUS=1, which lets long local campaigns build on each other).
# A crash leaves its input in fuzz/artifacts/<target>/ and the log in fuzz/logs/<target>.log;
# replay it with `cargo +nightly fuzz run <target> <artifact>`.
#
# Environment: FUZZ_SANITIZER (default `none`: the crate is safe Rust; `address` for ASan),
# FUZZ_SEED (libFuzzer's -seed, default 1), FUZZ_TIMEOUT (seconds one input may take, default
# 10), FUZZ_STABLE=1 (use the stable toolchain even when there is a nightly one).
set -uo pipefail
cd "$(dirname "$0")"

secs=${1:-30}
shift || true
if [ $# -gt 0 ]; then
    targets=("$@")
else
    targets=(kinematics profiles planner robot_files plan_json robot_roundtrip)
fi
sanitizer=${FUZZ_SANITIZER:-none}
seed=${FUZZ_SEED:-1}
timeout=${FUZZ_TIMEOUT:-10}

if ! cargo fuzz --version >/dev/null 2>&1; then
    echo "cargo-fuzz is missing: cargo install cargo-fuzz --locked" >&2
    exit 2
fi
# The fuzz build needs rustc's unstable flags: the nightly toolchain when there is one, else the
# stable one with RUSTC_BOOTSTRAP=1 (the same compiler with its unstable flags unlocked).
if [ "${FUZZ_STABLE:-0}" != 1 ] && cargo +nightly --version >/dev/null 2>&1; then
    toolchain=(+nightly)
else
    toolchain=()
    export RUSTC_BOOTSTRAP=1
    echo "fuzzing with $(rustc --version) and RUSTC_BOOTSTRAP=1"
fi

echo "building the fuzz targets (sanitizer: $sanitizer)"
if ! cargo "${toolchain[@]}" fuzz build --debug-assertions --sanitizer "$sanitizer" >logs.build 2>&1; then
    cat logs.build >&2
    exit 2
fi
rm -f logs.build

mkdir -p logs
failed=0
printf '\n%-16s %8s %14s  %s\n' target seconds "inputs tried" result
for t in "${targets[@]}"; do
    work=corpus-work/$t
    if [ "${FUZZ_KEEP_CORPUS:-0}" != 1 ]; then
        rm -rf "$work"
    fi
    mkdir -p "$work" "corpus/$t" "artifacts/$t"
    log=logs/$t.log
    cargo "${toolchain[@]}" fuzz run --debug-assertions --sanitizer "$sanitizer" "$t" "$work" "corpus/$t" -- \
        -max_total_time="$secs" -seed="$seed" -timeout="$timeout" -print_final_stats=1 \
        -close_fd_mask=1 >"$log" 2>&1
    rc=$?
    execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | tail -1 | grep -o '[0-9]*$')
    if [ -z "$execs" ]; then
        # A crash may stop libFuzzer before its final stats: take the last status line.
        execs=$(grep -o '^#[0-9]*' "$log" | tail -1 | tr -d '#')
    fi
    if [ $rc -eq 0 ] && ! [ "${execs:-0}" -gt 0 ] 2>/dev/null; then
        # A run that tried no input proves nothing: a broken target or harness, not a pass.
        failed=1
        result="FAILED: no input was executed (log fuzz/$log)"
    elif [ $rc -eq 0 ]; then
        result="no crash"
    else
        failed=1
        if grep -q 'NON-FINITE' "$log"; then
            kind="NaN/infinity in an Ok result"
        elif grep -q 'LIMIT:' "$log"; then
            kind="joint outside its limits"
        elif grep -q 'RANGE:' "$log"; then
            kind="value out of its range (s outside [0, 1], a non-positive duration)"
        elif grep -q 'ERROR: libFuzzer: timeout' "$log"; then
            kind="timeout (> ${timeout} s for one input)"
        elif grep -q 'out-of-memory' "$log"; then
            kind="out of memory"
        else
            kind="panic"
        fi
        artifact=$(grep -o 'Test unit written to [^ ]*' "$log" | tail -1 | sed 's/Test unit written to //')
        result="CRASH: $kind; input ${artifact:-?}; log fuzz/$log"
    fi
    printf '%-16s %8s %14s  %s\n' "$t" "$secs" "${execs:-?}" "$result"
done

if [ $failed -ne 0 ]; then
    echo
    echo "fuzzing found a crash, or a target ran no input: see the lines above"
    exit 1
fi
echo
echo "fuzzing found no crash"
