#!/usr/bin/env bash
# Usage: check-bad-params.sh TOOL PARAMS.xml WORKDIR [EXPECTED_EXIT]
# Runs TOOL on PARAMS.xml with --output-dir WORKDIR/out, once normally and once with --validate.
# A bad file (EXPECTED_EXIT 2, the default) must: exit 2; name "PARAMS.xml:LINE:" and the fragment
# given by its "expect-line:" / "expect:" comment on stderr; and leave no file behind.
# A good file (EXPECTED_EXIT 0) must pass --validate, again without writing anything.
set -u
tool=$1 params=$2 work=$3 expected=${4:-2}
fail() { echo "FAIL [$(basename "$params")]: $*" >&2; exit 1; }

line=$(grep -m1 -o 'expect-line:[[:space:]]*[0-9]*' "$params" | grep -o '[0-9]*$')
fragment=$(grep -m1 'expect:' "$params" | sed 's/.*expect:[[:space:]]*//; s/[[:space:]]*-->.*$//; s/[[:space:]]*$//')
if [ "$expected" = 2 ] && { [ -z "$line" ] || [ -z "$fragment" ]; }; then
  fail "no expect-line/expect comment in $params"
fi

modes=("--validate")
[ "$expected" = 2 ] && modes=("" "--validate")
for mode in "${modes[@]}"; do
  rm -rf "$work" && mkdir -p "$work" || fail "cannot create $work"
  ( cd "$work" && "$tool" "$params" --output-dir "$work/out" $mode >"$work/../stdout.txt" 2>"$work/../stderr.txt" )
  rc=$?
  err=$(cat "$work/../stderr.txt")
  [ "$rc" = "$expected" ] || fail "${mode:-run}: exit code $rc, expected $expected; stderr: $err"
  if [ "$expected" = 2 ]; then
    grep -qF -- "$params:$line: " "$work/../stderr.txt" || fail "${mode:-run}: stderr does not name $params:$line: $err"
    grep -qF -- "$fragment" "$work/../stderr.txt" || fail "${mode:-run}: stderr lacks '$fragment': $err"
  fi
  left=$(find "$work" -mindepth 1 | head -5)
  [ -z "$left" ] || fail "${mode:-run}: files were written: $left"
done
echo "ok: $(basename "$params") (exit $expected${line:+, line $line})"
