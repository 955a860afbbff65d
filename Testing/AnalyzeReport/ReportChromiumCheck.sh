#!/usr/bin/env bash
# Loads an analysis report in headless Chromium and fails unless it loads cleanly:
#   ReportChromiumCheck.sh [--generate FIXTURE_EXE | --analyze PSSM_ANALYZE PARTICLE_DIR] DIR
# With --generate, FIXTURE_EXE DIR writes the report first; with --analyze, pssm-analyze runs on an
# analysis file listing PARTICLE_DIR/*.particles (point_files only) with --output-dir DIR. Checks: chromium exits 0, the DOM
# has the report heading, stderr shows no failed resource loads, and (through a checker page that
# inspects the report in an iframe) every <img> decoded with a non-zero size. A screenshot is
# left in DIR/../<name>-screenshot.png for people to look at.
set -euo pipefail
if [ "${1:-}" = "--generate" ]; then
  fixture=$2; dir=$3
  rm -rf "$dir"
  "$fixture" "$dir"
elif [ "${1:-}" = "--analyze" ]; then
  analyze=$2; particles=$3; dir=$4
  rm -rf "$dir"
  mkdir -p "$dir"
  xml="$dir.analysis.xml"
  { echo '<?xml version="1.0" ?>'; echo '<point_files>'; ls "$particles"/*.particles; echo '</point_files>'; } >"$xml"
  "$analyze" "$xml" --output-dir "$dir"
else
  dir=$1
fi
report="$(cd "$dir" && pwd)/report.html"
[ -f "$report" ] || { echo "FAIL: $report does not exist"; exit 1; }
command -v chromium >/dev/null || { echo "FAIL: chromium not installed (cmake/install-deps.sh installs it)"; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
flags=(--headless --disable-gpu --no-sandbox --user-data-dir="$work/profile" --enable-logging=stderr --v=0)

rc=0
timeout 120 chromium "${flags[@]}" --dump-dom "file://$report" >"$work/dom.html" 2>"$work/stderr.txt" || rc=$?
[ "$rc" -eq 0 ] || { echo "FAIL: chromium exited with $rc"; tail -20 "$work/stderr.txt"; exit 1; }
grep -q '<h1>ParticleSSM shape analysis' "$work/dom.html" || { echo "FAIL: report heading not in the DOM"; exit 1; }
if grep -E 'Failed to load|ERR_FILE_NOT_FOUND|net::ERR_|Uncaught' "$work/stderr.txt"; then
  echo "FAIL: resource errors while loading the report"; exit 1
fi

# Every image decoded: a checker page beside the report looks into it (file access allowed).
checker="$(dirname "$report")/.chromium-check.html"
cat >"$checker" <<'HTML'
<!DOCTYPE html><html><head><title>check</title></head><body>
<iframe id="f" src="report.html" width="1200" height="800"></iframe><pre id="out">pending</pre>
<script>
document.getElementById("f").addEventListener("load", function () {
  var d = this.contentDocument, im = d.images, bad = [];
  for (var i = 0; i < im.length; i++)
    if (!(im[i].complete && im[i].naturalWidth > 0)) bad.push(im[i].getAttribute("src"));
  document.getElementById("out").textContent = "images=" + im.length + " broken=" + bad.length + " " + bad.join(" ");
});
</script></body></html>
HTML
rc=0
timeout 120 chromium "${flags[@]}" --allow-file-access-from-files --virtual-time-budget=10000 --dump-dom \
  "file://$checker" >"$work/check.html" 2>/dev/null || rc=$?
rm -f "$checker"
[ "$rc" -eq 0 ] || { echo "FAIL: chromium exited with $rc on the checker page"; exit 1; }
result=$(grep -o 'images=[0-9]* broken=[0-9]*[^<]*' "$work/check.html" || true)
echo "image check: ${result:-no result}"
case "$result" in
  "images=0 "*|"") echo "FAIL: no images found in the report"; exit 1 ;;
  *" broken=0"*) ;;
  *) echo "FAIL: broken images"; exit 1 ;;
esac

shot="$(dirname "$(dirname "$report")")/$(basename "$(dirname "$report")")-screenshot.png"
timeout 120 chromium "${flags[@]}" --hide-scrollbars --window-size=1200,2400 --screenshot="$shot" "file://$report" \
  >/dev/null 2>&1
[ -s "$shot" ] || { echo "FAIL: no screenshot"; exit 1; }
echo "OK: $report loads cleanly; screenshot $shot"
