#!/usr/bin/env bash
# Every test suite: TypeScript types and formatting, TypeScript unit tests, the Python training package,
# and the browser end-to-end tests in headless Chromium. Installs what is missing first (idempotent).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"

bash scripts/setup-system.sh
[ -d node_modules ] || npm install --no-audit --no-fund

echo "== TypeScript: types and formatting"
npx tsc --noEmit
npx prettier --check . >/dev/null || { npx prettier --check .; exit 1; }

echo "== TypeScript: unit tests"
npx vitest run --project unit

echo "== Python: training package"
bash scripts/test-python.sh

echo "== Browser: end-to-end tests (headless Chromium)"
npx vitest run --project e2e
