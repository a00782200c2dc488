#!/bin/bash
# eval.sh — `mobrender eval`: one expression (values, --set, errors and exit codes) and the
# --jsonl batch protocol on the vanilla corpus (2319 lines, no err).
# usage: eval.sh MOBRENDER SOURCE_DIR SHARED_DIR
set -u
bin=$1 src=$2 shared=$3
fails=0
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }

# expect_out WANT ARGS... — stdout must be exactly WANT and the exit code 0
expect_out() {
  local want=$1; shift
  local got rc
  got=$("$bin" "$@" 2>"$tmp/err"); rc=$?
  [ "$rc" -eq 0 ] || fail "mobrender $* exited $rc: $(cat "$tmp/err")"
  [ "$got" = "$want" ] || fail "mobrender $*: got '$got', want '$want'"
}
# expect_rc CODE ARGS... — the exit code must be CODE
expect_rc() {
  local want=$1; shift
  "$bin" "$@" >"$tmp/out" 2>"$tmp/err"; local rc=$?
  [ "$rc" -eq "$want" ] || fail "mobrender $* exited $rc, want $want"
}

# (each start of the full binary costs ~0.5 s of shared-library loading: keep invocations few)
expect_out 6.5 eval 'q.a * 2 + v.x' --set q.a=3 --set v.x=0.5
expect_out 3 eval --set 'query.f(1)=2' --set "q.get_name='toast'" -- "q.f(1) + q.f(5) + (q.get_name == 'toast')"
expect_out -1 eval -- '-1'
got=$("$bin" eval --writes 'v.a = 2; t.b = v.a * 3;' 2>/dev/null)
[ "$got" = "$(printf '0\nvariable.a = 2\ntemp.b = 6')" ] || fail "--writes printed '$got'"

# syntax error: exit 3, message with code and caret on stderr
expect_rc 3 eval '1 +* 2'
grep -q "unexpected token '\*' \[E2001\]" "$tmp/err" || fail "syntax error message: $(cat "$tmp/err")"
grep -q '<expression>:1:4:' "$tmp/err" || fail "syntax error position: $(cat "$tmp/err")"
# runtime problems are warnings (exit 0); --strict makes them errors (exit 3)
expect_rc 0 eval 'q.nothing_bound + 1'
grep -q 'unknown query' "$tmp/err" || fail "no unknown-query warning: $(cat "$tmp/err")"
expect_rc 3 --strict eval 'q.nothing_bound + 1'
# a struct copy of a struct whose value is unset is no unset read, so --strict passes; the
# members are copied before the value is stored
got=$("$bin" --strict eval --writes 'v.a.x = 1; v.a.y = 2; v.c = v.a; return v.c.y;' 2>"$tmp/err"); rc=$?
[ "$rc" -eq 0 ] && [ ! -s "$tmp/err" ] || fail "--strict struct copy exited $rc: $(cat "$tmp/err")"
[ "$got" = "$(printf '2\nvariable.a.x = 1\nvariable.a.y = 2\nvariable.c.x = 1\nvariable.c.y = 2\nvariable.c = 0')" ] ||
  fail "struct copy --writes printed '$got'"
expect_rc 3 --strict eval 'v.c = v.nothing; return 1;' # nothing to copy: still an unset read
grep -q 'read of an unset variable.*\[E2102\]' "$tmp/err" || fail "unset copy source: $(cat "$tmp/err")"
# usage errors
expect_rc 2 eval
expect_rc 2 eval '1' '2'
expect_rc 2 eval --no-such-option '1'
expect_rc 2 eval --set novalue '1'
expect_rc 2 eval --jsonl "$tmp/none.jsonl"
expect_rc 0 eval --help
grep -q -- '--jsonl' "$tmp/out" || fail "--help does not mention --jsonl"
expect_rc 3 eval --jsonl "$tmp/none.jsonl" --env "$tmp/none.tsv"

# --jsonl on a small batch read from stdin
printf 'this\t0.5\nquery.q\t2\n' > "$tmp/env.tsv"
printf '%s\n' '{"id":"a","expr":"this * q.q"}' '{"id":"b","expr":"1 +"}' \
  '{"id":"c","expr":"v.x = 12.5;"}' '{"id":"d","expr":"array.s[3]","arrays":{"array.s":["texture.x","texture.y"]}}' \
  '{"id":"e","expr":"1/0 + math.sqrt(-1)"}' '{"id":"f","expr":"1 + 2 * 3"}' '{"id":"g","expr":"Texture.Default"}' \
  '{"id":"h","expr":"t.i = 0; loop(5000, { t.i = t.i + 1; }); return t.i;"}' '{"id":"i","expr":"math.sign(0) + 1"}' \
  '{"id":"j","expr":"v.x = 0; v.y = 1; loop(10, { t.x = v.x + v.y; v.x = v.y; v.y = t.x; (v.y > 20) ? break; }); return v.y;"}' \
  > "$tmp/cases.jsonl"
"$bin" eval --jsonl - --env "$tmp/env.tsv" < "$tmp/cases.jsonl" > "$tmp/out" 2>"$tmp/err"; rc=$?
[ "$rc" -eq 0 ] || fail "--jsonl batch exited $rc"
want='{"id":"a","num":1}
{"id":"b","err":"1:4: unexpected end of expression"}
{"id":"c","num":0,"writes":{"variable.x":{"num":12.5}}}
{"id":"d","str":"texture.y"}
{"id":"e","num":"nan"}
{"id":"f","num":7}
{"id":"g","str":"texture.default"}
{"id":"h","num":1024,"writes":{"temp.i":{"num":1024}}}
{"id":"i","num":0}
{"id":"j","num":21,"writes":{"variable.x":{"num":13},"variable.y":{"num":21},"temp.x":{"num":21}}}'
[ "$(cat "$tmp/out")" = "$want" ] || fail "--jsonl batch printed: $(cat "$tmp/out")"

# the vanilla corpus
corpus=$shared/molang/vanilla-corpus.jsonl env=$shared/molang/env.tsv
if [ ! -f "$corpus" ] || [ ! -f "$env" ]; then
  echo "SKIP: $corpus or $env is absent (basic checks: $fails failures)"
  [ "$fails" -eq 0 ] && exit 77 || exit 1
fi
"$bin" eval --jsonl "$corpus" --env "$env" > "$tmp/corpus.out" 2>"$tmp/corpus.err"; rc=$?
[ "$rc" -eq 0 ] || fail "--jsonl corpus exited $rc"
lines=$(wc -l < "$tmp/corpus.out")
errs=$(grep -c '"err"' "$tmp/corpus.out")
nums=$(grep -c '^{"id":"[^"]*","num"' "$tmp/corpus.out")
strs=$(grep -c '^{"id":"[^"]*","str"' "$tmp/corpus.out")
echo "corpus: $lines lines, $nums num, $strs str, $errs err"
[ "$lines" -eq 2319 ] || fail "corpus printed $lines lines, want 2319"
[ "$errs" -eq 0 ] || fail "corpus has $errs err lines: $(grep '"err"' "$tmp/corpus.out" | head -3)"
[ "$(grep -c '^{"id":"v[0-9]*",' "$tmp/corpus.out")" -eq 2319 ] || fail "corpus lines without an id"
# ids in input order, spot values worked from env.tsv
[ "$(cut -d'"' -f4 "$tmp/corpus.out" | head -3 | tr '\n' ' ')" = "v0001 v0002 v0003 " ] || fail "corpus order"
grep -qx '{"id":"v2076","str":"texture.cyan"}' "$tmp/corpus.out" || fail "v2076: $(grep '"v2076"' "$tmp/corpus.out")"
# -20 + 0.73 + -1.39 through context.owning_entity->
grep -qx '{"id":"v1608","num":-20.6599998}' "$tmp/corpus.out" || fail "v1608: $(grep '"v1608"' "$tmp/corpus.out")"
grep -q '^{"id":"v0005","num":0,"writes":{"variable.holding_trident":' "$tmp/corpus.out" || fail "v0005 writes"

[ "$fails" -eq 0 ] && echo "cli.eval: all checks passed" || echo "cli.eval: $fails failures"
[ "$fails" -eq 0 ]
