#!/usr/bin/env bash
# Fails when docs/parameters/*.md differ from what the tools' parameter tables generate.
set -euo pipefail
bin="$1"; docs="$2"
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
bash "$(dirname "$0")/../../cmake/gen-param-docs.sh" "$bin" "$tmp"
status=0
for f in "$tmp"/*.md; do
  name="$(basename "$f")"
  if ! diff -q "$f" "$docs/$name" >/dev/null 2>&1; then
    echo "docs/parameters/$name is out of date: run cmake/gen-param-docs.sh"
    status=1
  fi
done
exit $status
