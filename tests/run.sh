#!/usr/bin/env bash
# Runs every test binary in BUILD/tests and every tests/*_test.sh for each build
# directory given (default: build), then the fuzzers for $FUZZ_SECONDS seconds each
# if set, and prints one summary line "N passed, N failed" over all of them.
# Two lanes share the machine's two cores: the long export test (wine), the fuzzers and
# the sanitized builds' shell tests run beside everything else. The main lane's reports
# are printed as each test ends, the other lane's after it, so the output reads the same
# whatever finished first.
set -u
# the tests run as from a user's shell: not inside the make that started them
unset MAKEFLAGS MFLAGS MAKELEVEL
[ $# -gt 0 ] || set -- build
work=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null; rm -rf "$work"' EXIT

count() { # sum cmocka's "[  PASSED  ] N" / "[  FAILED  ] N" and plain "N passed, N failed" lines in $1
    awk '/^\[  PASSED  \] [0-9]+/ { p += $4 }
         /^\[  FAILED  \] [0-9]+ test/ { f += $4 }
         /^[0-9]+ passed, [0-9]+ failed$/ { p += $1; f += $3 }
         END { print p + 0, f + 0 }' "$1"
}

# run_one LANE NAME CMD...: runs CMD, appends its report to LANE's report and "P F NAME" to
# LANE's tally
run_one() {
    local lane=$1 name=$2; shift 2
    local log="$work/$lane.log"
    local t0=$SECONDS
    "$@" >"$log" 2>&1
    local rc=$?
    read -r p f < <(count "$log")
    if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then
        f=1 # crashed or exited non-zero without a summary: count it as a failure
    fi
    {
        [ "$f" -ne 0 ] || [ "$rc" -ne 0 ] && sed 's/^/    /' "$log"
        printf "  %-32s %d ok, %d failing (%d s)\n" "$name" "$p" "$f" $((SECONDS - t0))
    } >>"$work/$lane.report"
    if [ "$lane" = lane0 ]; then # as it happens
        cat "$work/lane0.report"
        : >"$work/lane0.report"
    fi
    echo "$p $f $name" >>"$work/$lane.tally"
}

# lane 1: the export test of the plain build (its wine checks are most of the time), the
# fuzzers, then the sanitized builds' shell tests; its window tests use displays from :190
# on, lane 0's from :90
lane1() {
    export XVFB_FIRST=190
    for build in "$@"; do
        case $build in *san*) continue ;; esac
        [ -f tests/export_test.sh ] && run_one lane1 "tests/export_test.sh ($build)" bash tests/export_test.sh "$build"
    done
    if [ -n "${FUZZ_SECONDS:-}" ]; then
        run_one lane1 "fuzzers, ${FUZZ_SECONDS} s each" scripts/fuzz.sh "$FUZZ_SECONDS"
    fi
    for build in "$@"; do
        case $build in *san*) ;; *) continue ;; esac
        for s in tests/*_test.sh; do
            [ -f "$s" ] && run_one lane1 "$s ($build)" bash "$s" "$build"
        done
    done
}

# lane 0: every build's test programs, and the plain build's shell tests but the export's
lane0() {
    export XVFB_FIRST=90
    for build in "$@"; do
        echo "$build:"
        for t in "$build"/tests/test_*; do
            [ -x "$t" ] || continue
            case $t in *.o|*.d) continue ;; esac
            run_one lane0 "$t" "$t"
        done
        case $build in *san*) continue ;; esac # lane 1 runs the sanitized builds' shell tests
        for s in tests/*_test.sh; do
            [ -f "$s" ] || continue
            [ "$s" = tests/export_test.sh ] && continue # lane 1
            run_one lane0 "$s ($build)" bash "$s" "$build"
        done
    done
}

: >"$work/lane0.report" >"$work/lane1.report" >"$work/lane0.tally" >"$work/lane1.tally"
lane1 "$@" &
lane1_pid=$!
lane0 "$@"
wait "$lane1_pid"
echo "export, fuzzers and the sanitized builds' shell tests:"
cat "$work/lane1.report"

passed=0 failed=0 broken=()
while read -r p f name; do
    passed=$((passed + p))
    failed=$((failed + f))
    [ "$f" -eq 0 ] || broken+=("$name")
done < <(cat "$work/lane0.tally" "$work/lane1.tally")
[ ${#broken[@]} -eq 0 ] || echo "failing: ${broken[*]}"
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
