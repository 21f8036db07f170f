#!/usr/bin/env bash
# Runs every test binary in BUILD/tests and every tests/*_test.sh for each build
# directory given (default: build), then the fuzzers for $FUZZ_SECONDS seconds each
# if set, and prints one summary line "N passed, N failed" over all of them.
set -u
[ $# -gt 0 ] || set -- build
passed=0 failed=0 broken=()
log=$(mktemp)
trap 'rm -f "$log"' EXIT

count() { # sum cmocka's "[  PASSED  ] N" / "[  FAILED  ] N" and plain "N passed, N failed" lines in $log
    awk '/^\[  PASSED  \] [0-9]+/ { p += $4 }
         /^\[  FAILED  \] [0-9]+ test/ { f += $4 }
         /^[0-9]+ passed, [0-9]+ failed$/ { p += $1; f += $3 }
         END { print p + 0, f + 0 }' "$log"
}

run_one() {
    local name=$1; shift
    : >"$log"
    "$@" >"$log" 2>&1
    local rc=$?
    read -r p f < <(count)
    if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then
        f=1 # crashed or exited non-zero without a summary: count it as a failure
    fi
    if [ "$f" -ne 0 ] || [ "$rc" -ne 0 ]; then
        broken+=("$name")
        sed 's/^/    /' "$log"
    fi
    printf "  %-32s %d ok, %d failing\n" "$name" "$p" "$f"
    passed=$((passed + p))
    failed=$((failed + f))
}

for build in "$@"; do
    echo "$build:"
    for t in "$build"/tests/test_*; do
        [ -x "$t" ] || continue
        case $t in *.o|*.d) continue ;; esac
        run_one "$t" "$t"
    done
    for s in tests/*_test.sh; do
        [ -f "$s" ] || continue
        run_one "$s ($build)" bash "$s" "$build"
    done
done
if [ -n "${FUZZ_SECONDS:-}" ]; then
    echo "fuzzers, ${FUZZ_SECONDS} s each:"
    run_one fuzz scripts/fuzz.sh "$FUZZ_SECONDS"
fi

[ ${#broken[@]} -eq 0 ] || echo "failing: ${broken[*]}"
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
