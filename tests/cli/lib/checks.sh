# tests/cli/lib/checks.sh — sourced by cli test scripts (kept out of the cli/*.sh glob, so it is
# not a test itself): pass/fail counters with ok and bad, a scratch directory $tmp removed at exit,
# and checks_summary NAME, the script's last command (prints the counts; its status is the test's).
set -u
pass=0 fail=0
ok() { pass=$((pass + 1)); }
bad() { echo "FAIL $*"; fail=$((fail + 1)); }
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
checks_summary() {
  echo "$1: $pass passed, $fail failed"
  [ "$fail" -eq 0 ]
}
