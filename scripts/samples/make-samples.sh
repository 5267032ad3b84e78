#!/usr/bin/env bash
# Makes the demo's sample sentences in public/samples/ (and their list, samples.json), reproducibly:
#   - synthetic speech from espeak-ng, several voices and languages (no speaker's likeness, no licence terms);
#   - the audio (and one video) of two GRID speaker-s1 clips from the test split (CC BY 4.0, credited).
# Every file is 16 kHz mono 16-bit PCM WAV with 0.5 s of silence before and after the speech, so it plays in any
# browser and also works as a fake microphone for Chromium (--use-file-for-fake-audio-capture).
# Needs espeak-ng, sox and ffmpeg (scripts/setup-system.sh); the GRID copy only when the GRID samples are remade:
#   bash scripts/samples/make-samples.sh [GRID_DIR]   (default ../shared/data/grid-s1 from the repository root)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
out="$root/public/samples"
grid="${1:-$root/../shared/data/grid-s1}"
rate_hz=16000
pad_seconds=0.5
mkdir -p "$out"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

# name | espeak-ng voice | words per minute | language (BCP 47) | text
synthetic=(
  "espeak-en-us|en-us|150|en-US|The quick brown fox jumps over the lazy dog."
  "espeak-en-gb-f|en-gb+f3|140|en-GB|Speech drives the face, one frame at a time."
  "espeak-de|de|145|de|Guten Morgen, wie geht es Ihnen heute?"
  "espeak-fr-f|fr+f2|150|fr|Bonjour, je suis un visage qui parle."
  "espeak-es|es|150|es|Hola, me llamo Rosa y hablo español."
  "espeak-cmn|cmn|130|zh|你好，我是一个会说话的人脸。"
)
grid_clips=(bbaf3s bbas2p) # test split, so no model was trained on them

pad() { sox -R -D "$1" -r "$rate_hz" -c 1 -b 16 -e signed-integer "$2" pad "$pad_seconds" "$pad_seconds"; }
# Seconds; ffprobe reads the video too.
duration() { ffprobe -v error -show_entries format=duration -of csv=p=0 "$1"; }

manifest="$work/samples.json"
echo '[' >"$manifest"
first=1
entry() { # name file language title credit
  [ "$first" -eq 1 ] || echo ',' >>"$manifest"
  first=0
  printf '  {"name": "%s", "file": "%s", "language": "%s", "title": "%s", "durationSeconds": %.3f, "credit": "%s"}' \
    "$1" "$2" "$3" "$4" "$(duration "$out/$2")" "$5" >>"$manifest"
}

for line in "${synthetic[@]}"; do
  IFS='|' read -r name voice wpm language text <<<"$line"
  espeak-ng -v "$voice" -s "$wpm" -w "$work/$name.raw.wav" "$text"
  pad "$work/$name.raw.wav" "$out/$name.wav"
  entry "$name" "$name.wav" "$language" "$text" "espeak-ng $(espeak-ng --version | awk '{print $4}') voice $voice"
done

if [ -d "$grid/clips" ]; then
  for clip in "${grid_clips[@]}"; do
    words="$(awk '{ sub(/\r$/, ""); if ($3 != "sil") printf "%s ", $3 }' "$grid/align/$clip.align" | sed 's/ $//')"
    ffmpeg -v error -y -i "$grid/clips/$clip.mp4" -vn -ac 1 -ar "$rate_hz" "$work/$clip.raw.wav"
    pad "$work/$clip.raw.wav" "$out/grid-$clip.wav"
    entry "grid-$clip" "grid-$clip.wav" "en-GB" "$words" "GRID corpus speaker s1, clip $clip (Cooke et al. 2006), CC BY 4.0"
  done
  install -m 644 "$grid/clips/${grid_clips[0]}.mp4" "$out/grid-${grid_clips[0]}.mp4"
  words="$(awk '{ sub(/\r$/, ""); if ($3 != "sil") printf "%s ", $3 }' "$grid/align/${grid_clips[0]}.align" | sed 's/ $//')"
  entry "grid-${grid_clips[0]}-video" "grid-${grid_clips[0]}.mp4" "en-GB" "$words (video)" \
    "GRID corpus speaker s1, clip ${grid_clips[0]} (Cooke et al. 2006), CC BY 4.0"
else
  echo "make-samples: $grid not found: GRID samples kept as they are" >&2
fi
printf '\n]\n' >>"$manifest"
# Pretty-printed the way Prettier prints JSON, so `prettier --check .` stays green.
node -e 'const fs = require("fs"); fs.writeFileSync(process.argv[2], JSON.stringify(JSON.parse(fs.readFileSync(process.argv[1], "utf8")), null, 2) + "\n");' "$manifest" "$out/samples.json"
echo "make-samples: wrote $(ls "$out" | wc -l) files to public/samples/"
