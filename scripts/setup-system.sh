#!/usr/bin/env bash
# Installs the Debian packages the tests and the training pipeline need: Chromium (browser tests),
# ffmpeg (video decoding), espeak-ng and sox (speech fixtures). Idempotent: does nothing when all are present.
set -euo pipefail

packages=(chromium ffmpeg espeak-ng sox)
commands=(chromium ffmpeg espeak-ng sox)

missing=()
for i in "${!commands[@]}"; do
  command -v "${commands[$i]}" >/dev/null 2>&1 || missing+=("${packages[$i]}")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup-system: chromium, ffmpeg, espeak-ng, sox already installed"
  exit 0
fi

echo "setup-system: installing Debian packages: ${missing[*]}"
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
"${sudo_cmd[@]}" apt-get update -qq
DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "setup-system: done"
