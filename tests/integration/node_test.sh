#!/usr/bin/env bash
# Runs one node test script of web/tests: node_test.sh SCRIPT ARGS...  Exit 77 (skipped, with
# the reason printed) only when node is not installed; missing npm packages are a failure.
set -uo pipefail
WEB="$(cd "$(dirname "$0")/../../web" && pwd)"
if ! command -v node > /dev/null; then
  echo "SKIPPED: node is not installed (scripts/setup.sh installs nodejs and the npm packages)"
  exit 77
fi
if [ ! -d "$WEB/node_modules/@mcap/core" ]; then
  echo "FAIL: $WEB/node_modules is missing or incomplete; run scripts/setup.sh (npm ci in web/)"
  exit 1
fi
script="$1"
shift
exec node "$WEB/tests/$script" "$@"
