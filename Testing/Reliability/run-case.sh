#!/usr/bin/env bash
# Usage: run-case.sh BIN_DIR DATA_DIR CASE.sh WORK [ARG]
# One bad-input case of the reliability corpus (issue 15). CASE.sh defines:
#   setup      a function that makes the inputs in the current directory (WORK/files)
#   run_case   a function that runs the tool (tools as "$BIN/pssm-...", test data in $DATA,
#              the case's extra argument in $ARG)
#   expect_code   the exit code (default 2)
#   expect        a fragment stderr must contain (literal)
# The run must exit with expect_code within 60 s, print the fragment on stderr, and leave the
# folder exactly as setup made it: no new file (temporaries included), no file changed
# (sha256 of every file, the type of every entry compared before and after).
set -u
BIN=$1 DATA=$2 case_file=$3 work=$4 ARG=${5:-}
export BIN DATA ARG
name=$(basename "$case_file" .sh)${ARG:+-$ARG}
fail() { echo "FAIL [$name]: $*" >&2; exit 1; }
expect_code=2
expect=""
W=$work/files  # where the case runs: its expected messages may name absolute paths
# helpers for the cases: anchor-ellipsoid distance transforms as e<i>.nrrd, a native groom file
copy_dts() { for i in "$@"; do cp "$DATA/anchor-ellipsoids/dt/ellipsoid_0${i}_DT.nrrd" "e$i.nrrd" || return 1; done; }
# two binary segmentations (spheres of radius 4 and 5 from pssm-generate) as e0.nrrd, e1.nrrd
make_segmentations() {
  printf '<family>sphere</family>\n<sphere_radii>4 5</sphere_radii>\n' > "$work/spheres.xml" &&
    "$BIN/pssm-generate" "$work/spheres.xml" --output-dir "$work/spheres" -q &&
    mv "$work/spheres/sphere_000.nrrd" e0.nrrd && mv "$work/spheres/sphere_001.nrrd" e1.nrrd
}
groom_file() {
  printf '<groom>\n<inputs>e0.nrrd e1.nrrd</inputs>\n<output_dir>out</output_dir>\n%s\n<steps>\n%s\n</steps>\n</groom>\n' \
    "${1:-}" "${2:-<distance/>}" > g.xml
}
# shellcheck source=/dev/null
source "$case_file"
[ -n "$expect" ] || fail "the case sets no expected message fragment"

rm -rf "$work" && mkdir -p "$work/files" || fail "cannot create $work"
cd "$work/files" || fail "cannot enter $work/files"
setup || fail "setup failed"
snapshot() {
  find . -mindepth 1 -printf '%y %p\n' | LC_ALL=C sort
  find . -type f -print0 | LC_ALL=C sort -z | xargs -0r sha256sum
}
before=$(snapshot)
( run_case ) >"$work/stdout.txt" 2>"$work/stderr.txt" &
pid=$!
# a hang (a FIFO read, say) is a failure: killed after 60 s
sleep 60 >/dev/null 2>&1 &
sleeper=$!
while kill -0 $pid 2>/dev/null; do
  if ! kill -0 $sleeper 2>/dev/null; then
    kill -9 $pid 2>/dev/null
    break
  fi
  sleep 0.1
done
wait $pid
rc=$?
kill $sleeper 2>/dev/null
wait $sleeper 2>/dev/null
err=$(cat "$work/stderr.txt")
[ "$rc" = "$expect_code" ] || fail "exit code $rc, expected $expect_code; stderr: $err"
grep -qF -- "$expect" "$work/stderr.txt" || fail "stderr lacks '$expect': $err"
after=$(snapshot)
if [ "$before" != "$after" ]; then
  diff <(echo "$before") <(echo "$after") >&2
  fail "the run changed the folder (outputs written or inputs modified)"
fi
echo "ok: $name (exit $rc: $expect)"
