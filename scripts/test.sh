#!/usr/bin/env bash
# Every test suite: TypeScript types and formatting, TypeScript unit tests, the Python training package,
# and the browser end-to-end tests in headless Chromium (and Firefox ESR for the core runtime scenarios). Installs what is missing first (idempotent), then
# prints the test counts of each suite and the time it took.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"

bash scripts/setup-system.sh
[ -d node_modules ] || npm install --no-audit --no-fund
# The Python suite needs the venv (the TypeScript suites run with Node alone: their Python outputs are committed fixtures).
bash scripts/setup-python.sh

logs="$(mktemp -d)"
trap 'rm -rf "$logs"' EXIT
summary=()

# run NAME COMMAND...: runs one suite with its output shown and kept, and records its time.
run() {
  local name="$1"
  shift
  local started=$SECONDS
  "$@" 2>&1 | tee "$logs/$name.log"
  summary+=("$name|$((SECONDS - started))")
}

echo "== TypeScript: types and formatting"
npx tsc --noEmit
npx prettier --check . >/dev/null || { npx prettier --check .; exit 1; }

echo "== TypeScript: unit tests"
run unit npx vitest run --project unit

echo "== Python: training package"
run python bash scripts/test-python.sh

echo "== Browser: end-to-end tests (headless Chromium; the core runtime tests also in Firefox ESR)"
run e2e npx vitest run --project e2e

# vitest ends with "Tests  N passed (N)", pytest with "N passed in Xs"; colour codes stripped first.
echo "== Test counts"
passed=0
failed=0
for entry in "${summary[@]}"; do
  name="${entry%%|*}"
  seconds="${entry##*|}"
  counts="$(sed 's/\x1b\[[0-9;]*m//g' "$logs/$name.log" | grep -E '^ *Tests +[0-9]|^[0-9]+ passed|[0-9]+ (passed|failed|skipped).* in [0-9.]+s' | tail -1 | sed 's/^ *//')"
  printf '%-7s %s (%ss)\n' "$name" "${counts:-no count found}" "$seconds"
  passed=$((passed + $(grep -oE '[0-9]+ passed' <<<"$counts" | head -1 | cut -d' ' -f1 || echo 0)))
  failed=$((failed + $(grep -oE '[0-9]+ failed' <<<"$counts" | head -1 | cut -d' ' -f1 || echo 0)))
done
# One plain closing line for CI: every suite above passed (a failure stops this script first).
echo "total: ${passed} passed, ${failed} failed"
