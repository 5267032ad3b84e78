#!/usr/bin/env bash
# Installs the Debian packages the tests and the training pipeline need: Chromium, Firefox ESR and PulseAudio
# (browser tests; PulseAudio gives Firefox a null sound card),
# ffmpeg (video decoding), espeak-ng and sox (speech fixtures), Festival with three voices and flite
# (synthetic voices with exact phone timings for the closure evaluation). Idempotent: does nothing when all
# are present.
set -euo pipefail

# Each package with what shows it is installed: a command on PATH, or (for Festival voices) its folder.
packages=(chromium firefox-esr pulseaudio ffmpeg espeak-ng sox festival festvox-kallpc16k festvox-kdlpc16k festvox-us-slt-hts flite)
checks=(chromium firefox-esr pulseaudio ffmpeg espeak-ng sox festival
  /usr/share/festival/voices/english/kal_diphone
  /usr/share/festival/voices/english/ked_diphone
  /usr/share/festival/voices/us/cmu_us_slt_arctic_hts
  flite)

missing=()
for i in "${!checks[@]}"; do
  check="${checks[$i]}"
  if [[ "$check" == /* ]]; then
    [ -d "$check" ] || missing+=("${packages[$i]}")
  else
    command -v "$check" >/dev/null 2>&1 || missing+=("${packages[$i]}")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup-system: ${packages[*]} already installed"
  exit 0
fi

echo "setup-system: installing Debian packages: ${missing[*]}"
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
"${sudo_cmd[@]}" apt-get update -qq
DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "setup-system: done"
