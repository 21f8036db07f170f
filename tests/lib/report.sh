# report.sh: the shell tests' counting. ok NAME, bad NAME [DETAILS] (details indented below),
# finish: the summary line the runner reads ("N passed, N failed"), exit 0 only without failures.
pass=0 fail=0
ok() { pass=$((pass + 1)); echo "ok   $1"; }
bad() { fail=$((fail + 1)); echo "FAIL $1"; [ -n "${2:-}" ] && sed 's/^/     | /' <<<"$2"; }
finish() { echo "$pass passed, $fail failed"; [ "$fail" -eq 0 ]; exit $?; }
