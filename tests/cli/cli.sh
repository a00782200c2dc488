#!/usr/bin/env bash
# The command line itself: help, version, unknown command/option, missing arguments —
# each with its documented exit code (docs/cli.md) and message.
#   usage: cli.sh MOBRENDER SOURCE_DIR SHARED_DIR
set -u
bin="$1"
pass=0; fail=0
check() { # check NAME EXPECTED_RC PATTERN -- command…
  local name="$1" want="$2" pat="$3"; shift 4
  local out rc
  out="$("$@" 2>&1)"; rc=$?
  if [ "$rc" -ne "$want" ]; then
    echo "FAIL $name: exit $rc, expected $want"; echo "$out" | head -5; fail=$((fail+1)); return
  fi
  if [ -n "$pat" ] && ! grep -qE -- "$pat" <<<"$out"; then
    echo "FAIL $name: output lacks /$pat/"; echo "$out" | head -5; fail=$((fail+1)); return
  fi
  pass=$((pass+1))
}
check "no arguments"        2 '^usage: mobrender'                  -- "$bin"
check "--help"              0 '^usage: mobrender'                  -- "$bin" --help
check "--help lists all"    0 'turntable.*'                        -- "$bin" --help
check "--version"           0 '^mobrender [0-9]+\.[0-9]+\.[0-9]+$' -- "$bin" --version
check "unknown command"     2 "unknown command 'frobnicate'"      -- "$bin" frobnicate
check "unknown option"      2 "unknown option '--bogus'"          -- "$bin" --bogus
check "help unknown"        2 "unknown command 'nope'"            -- "$bin" help nope
for cmd in turntable render diff info eval pose export; do
  check "$cmd --help"       0 "usage: mobrender $cmd"             -- "$bin" "$cmd" --help
  check "help $cmd"         0 "usage: mobrender $cmd"             -- "$bin" help "$cmd"
  check "$cmd bad option"   2 "mobrender $cmd: "                   -- "$bin" "$cmd" --no-such-option
done
check "eval missing expr"   2 "mobrender eval: "                   -- "$bin" eval
check "diff missing arg"    2 "mobrender diff: "                   -- "$bin" diff only-one.png
check "render missing scene" 2 "mobrender render: "                -- "$bin" render
check "--help output to stdout" 0 '' -- bash -c "'$bin' --help 2>/dev/null | grep -q usage"
# no colour codes when stderr is not a terminal
out="$("$bin" frobnicate 2>&1)"
if grep -q $'\033' <<<"$out"; then echo "FAIL colour codes on a pipe"; fail=$((fail+1)); else pass=$((pass+1)); fi
echo "cli: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
