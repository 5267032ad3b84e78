#!/usr/bin/env bash
# Creates training/.venv with the training package and its dependencies (torch, the legacy MediaPipe face
# mesh, onnx, onnxruntime, the reference DSP libraries used by the tests, Ray for --engine ray). Idempotent: a
# stamp file records the hash of training/pyproject.toml, and nothing is installed while it matches.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
venv="$root/training/.venv"
stamp="$venv/.speechface-installed"
want="$(sha256sum "$root/training/pyproject.toml" | cut -d' ' -f1)"

if [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$want" ]; then
  echo "setup-python: training/.venv is up to date"
  exit 0
fi

python="${PYTHON:-python3}"
if ! "$python" -c 'import sys; sys.exit(0 if (3, 10) <= sys.version_info[:2] <= (3, 12) else 1)'; then
  echo "setup-python: need Python 3.10-3.12 (mediapipe 0.10.21 has no wheels for others); set PYTHON=..." >&2
  exit 1
fi
echo "setup-python: installing training/.venv (torch is about 5 GB on first install; this takes minutes)"
[ -d "$venv" ] || "$python" -m venv "$venv"
"$venv/bin/pip" install -q --upgrade pip
"$venv/bin/pip" install -q -e "$root/training[dev,ray]"  # ray: --engine ray (training/README.md, Scale out with Ray)
echo "$want" > "$stamp"
echo "setup-python: done"
