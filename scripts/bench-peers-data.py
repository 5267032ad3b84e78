"""The data side of `npm run bench` (scripts/bench-peers.ts): the clips it plays, and the scores of what it recorded.

Run with the training package's interpreter (training/.venv/bin/python). Two commands, JSON in and out:

- `prepare --out DIR [--grid N] [--librispeech N] [--festival N]`: writes DIR/manifest.json and 16-bit mono WAVs.
  GRID s1 test clips (the fixed split of grid-s1/split.tsv) with their tracked mouth opening −(FAP 4 + 5) (FAP
  units, MNS/1024) at the video's frame times, read from the MediaPipe `prepare` cache (training/work/grid-s1/),
  or, for a clip that cache lacks, from `prepare` run on that clip alone into DIR/prepared/ (cached there);
  LibriSpeech utterances (the first seconds of each); Festival sentences (the closure sentences, a held-out voice)
  with their exact phone timings. Every clip's speech onset: the first 256-sample window whose RMS passes 0.01 of
  full scale, searched every 16 samples (as tests/e2e/runtimeRecorders.ts finds it).
- `score --manifest M --series S --out R`: S holds each method's mouth-opening track per clip (media seconds of
  what was heard, and the opening); R gets, per method, the mouth-opening r on the GRID clips (at lag 0 and at
  the best lag in −0.2..+0.6 s, mean over clips, tracks on the video's 25 Hz frames) and the closure AUC (open
  vowels vs /p b m/, closure.py) pooled over the Festival sentences, as shown and with the track moved back by the
  method's median best lag on GRID (what its mouth says about each phone once its delay is taken out).

The data are development copies in /work/shared/data (or SPEECHFACE_GRID_DIR, SPEECHFACE_LIBRISPEECH_DIR); when
absent the command says so and exits 2.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np

REPOSITORY = Path(__file__).resolve().parents[1]
GRID_DIR = Path(os.environ.get("SPEECHFACE_GRID_DIR", "/work/shared/data/grid-s1"))
LIBRISPEECH_DIR = Path(os.environ.get("SPEECHFACE_LIBRISPEECH_DIR", "/work/shared/data/librispeech-sample"))
PREPARED_GRID = REPOSITORY / "training" / "work" / "grid-s1"  # `prepare`'s cache of the training README
SENTENCES = REPOSITORY / "training" / "speechface_training" / "reference" / "closure-sentences.tsv"
FESTIVAL_VOICE = "cmu_us_slt_arctic_hts"  # held out of training (phones/voice_split.py)
LIBRISPEECH_SECONDS = 8.0  # the first seconds of each utterance
# Digital silence before each Festival sentence, so the mouth rests before the onset; and after every clip. GRID
# and LibriSpeech clips keep their own leading room noise (a step from digital silence to room noise is an onset
# of its own, which some methods open the mouth to).
LEAD_SILENCE_S = 0.8
TAIL_SILENCE_S = 0.4
LIBRISPEECH_MIN_ONSET_S = 0.3  # utterances whose speech starts sooner have no rest before it
ONSET_RMS = 0.01  # full scale 1: the least onset threshold
ONSET_FRACTION = 0.1  # of the clip's 95th-percentile window RMS: the onset threshold above a noise floor
ONSET_WINDOW = 256  # samples
MAX_LAG_S = 0.6
MIN_LAG_S = -0.2
LAG_STEP_S = 0.01


class BenchDataError(RuntimeError):
    """Data missing or unreadable; the message names it and the fix."""


def _require(path: Path, what: str) -> Path:
    if not path.exists():
        raise BenchDataError(
            f"the benchmark needs {what} at {path}, which is absent: it uses development copies of the corpora "
            "(see the README's Benchmarks section); set SPEECHFACE_GRID_DIR / SPEECHFACE_LIBRISPEECH_DIR to "
            "their folders"
        )
    return path


def onset_seconds(samples: np.ndarray, sample_rate_hz: float) -> float:
    """The end of the first 256-sample window (stepped by 16) whose RMS passes max(ONSET_RMS, ONSET_FRACTION of the
    95th percentile of the windows' RMS), s."""
    squares = np.concatenate([[0.0], np.cumsum(samples.astype(np.float64) ** 2)])
    ends = np.arange(ONSET_WINDOW, len(samples), 16)
    rms = np.sqrt(np.maximum(squares[ends] - squares[ends - ONSET_WINDOW], 0.0) / ONSET_WINDOW)
    threshold = max(ONSET_RMS, ONSET_FRACTION * float(np.percentile(rms, 95)))
    above = np.nonzero(rms > threshold)[0]
    if above.size == 0:
        raise BenchDataError("a clip without speech above -40 dBFS")
    return float(ends[above[0]] / sample_rate_hz)


def _write_wav(path: Path, samples: np.ndarray, sample_rate_hz: int) -> None:
    import soundfile

    path.parent.mkdir(parents=True, exist_ok=True)
    soundfile.write(str(path), samples, sample_rate_hz, subtype="PCM_16", format="WAV")


def _padded_wav(source: Path, out: Path, lead_s: float) -> Path:
    """`source` after `lead_s` and before TAIL_SILENCE_S of digital silence, 16-bit mono, at `out`."""
    import soundfile

    if not out.is_file():
        samples, rate = soundfile.read(str(source), dtype="int16", always_2d=True)
        mono = samples.mean(axis=1).astype(np.int16)
        lead, tail = np.zeros(int(lead_s * rate), np.int16), np.zeros(int(TAIL_SILENCE_S * rate), np.int16)
        _write_wav(out, np.concatenate([lead, mono, tail]), rate)
    return out


def _clip_entry(clip_id: str, corpus: str, wav: Path) -> dict:
    """The clip's padded WAV and its timing; every time in the manifest is in seconds of the padded WAV."""
    import soundfile

    samples, rate = soundfile.read(str(wav), dtype="float64", always_2d=False)
    return {
        "id": clip_id,
        "corpus": corpus,
        "wav": str(wav),
        "sampleRateHz": int(rate),
        "durationSeconds": len(samples) / rate,
        "onsetSeconds": onset_seconds(samples, rate),
    }


def _tracked_opening(npz_path: Path) -> dict:
    data = np.load(npz_path)
    fap_ids = [int(f) for f in data["fap_ids"]]
    faps = data["faps"]  # (T, F) FAP units
    opening = -(faps[:, fap_ids.index(4)] + faps[:, fap_ids.index(5)])
    return {
        "timesSeconds": [float(t) for t in data["frame_times_s"]],
        "opening": [float(v) for v in opening],
        "valid": [bool(v) for v in data["valid"]],
    }


def _prepare_clips(names: list[str], out: Path) -> Path:
    """`prepare` (MediaPipe tracking) on the named GRID clips only, into out/prepared/ (resumable)."""
    videos = out / "prepared-videos"
    videos.mkdir(parents=True, exist_ok=True)
    for name in names:
        link = videos / f"{name}.mp4"
        if not link.exists():
            link.symlink_to(GRID_DIR / "clips" / f"{name}.mp4")
    prepared = out / "prepared"
    command = [sys.executable, "-m", "speechface_training", "prepare", "--videos", str(videos), "--out", str(prepared)]
    subprocess.run(command + ["--no-progress"], check=True, cwd=REPOSITORY / "training")
    return prepared


def prepare(out: Path, *, grid: int, librispeech: int, festival: int) -> dict:
    import soundfile

    _require(GRID_DIR / "split.tsv", "GRID s1 (grid-s1/split.tsv, clips/)")
    _require(LIBRISPEECH_DIR, "the LibriSpeech sample")
    out.mkdir(parents=True, exist_ok=True)
    rows = [line.split("\t") for line in (GRID_DIR / "split.tsv").read_text().splitlines()[1:] if line.strip()]
    test = sorted(name for name, split in rows if split.strip() == "test")
    cached = [name for name in test if (PREPARED_GRID / "clips" / f"{name}.npz").is_file()]
    chosen = (cached + [name for name in test if name not in cached])[:grid]
    tracked_here = out / "prepared" / "clips"
    missing = [name for name in chosen if name not in cached and not (tracked_here / f"{name}.npz").is_file()]
    if missing:
        print(f"bench data: tracking {len(missing)} GRID clips with `prepare` ({', '.join(missing)})", file=sys.stderr)
        _prepare_clips(missing, out)
    clips = []
    for name in chosen:
        npz = PREPARED_GRID / "clips" / f"{name}.npz"
        if not npz.is_file():
            npz = out / "prepared" / "clips" / f"{name}.npz"
        extracted = out / "grid" / f"{name}.source.wav"
        if not extracted.is_file():
            video = _require(GRID_DIR / "clips" / f"{name}.mp4", f"the GRID clip {name}")
            extracted.parent.mkdir(parents=True, exist_ok=True)
            command = ["ffmpeg", "-v", "error", "-y", "-i", str(video), "-ac", "1", "-ar", "44100", "-c:a", "pcm_s16le"]
            subprocess.run(command + [str(extracted)], check=True)
        entry = _clip_entry(name, "grid-s1", _padded_wav(extracted, out / "grid" / f"{name}.wav", 0.0))
        # The corpus's word alignment is the onset (GRID's leading "silence" holds room noise above -40 dBFS).
        align = (GRID_DIR / "align" / f"{name}.align").read_text().split()
        if len(align) >= 3 and align[2] == "sil":
            entry["onsetSeconds"] = int(align[1]) / 25000.0
        entry["tracked"] = _tracked_opening(npz)
        clips.append(entry)

    chosen_utterances = 0
    for flac in sorted((LIBRISPEECH_DIR / "train-clean-100").glob("*.flac")):
        if chosen_utterances == librispeech:
            break
        cut = out / "librispeech" / f"{flac.stem}.source.wav"
        if not cut.is_file():
            samples, rate = soundfile.read(str(flac), dtype="int16", always_2d=False)
            _write_wav(cut, samples[: int(LIBRISPEECH_SECONDS * rate)], rate)
        entry = _clip_entry(flac.stem, "librispeech", _padded_wav(cut, out / "librispeech" / f"{flac.stem}.wav", 0.0))
        if entry["onsetSeconds"] >= LIBRISPEECH_MIN_ONSET_S:
            clips.append(entry)
            chosen_utterances += 1
    if chosen_utterances < librispeech:
        raise BenchDataError(f"{LIBRISPEECH_DIR}/train-clean-100 has fewer than {librispeech} usable utterances")

    if festival > 0:
        from speechface_training.phones.festival import read_sentences, synthesize_corpus
        from speechface_training.phones.timing import read_phone_tsv

        pairs = synthesize_corpus(read_sentences(SENTENCES)[:festival], FESTIVAL_VOICE, out / "voices", progress=False)
        for wav, tsv in pairs:
            padded = _padded_wav(wav, out / "festival" / f"{wav.stem}.wav", LEAD_SILENCE_S)
            entry = _clip_entry(f"{FESTIVAL_VOICE}/{wav.stem}", "festival", padded)
            lead = LEAD_SILENCE_S
            entry["phones"] = [
                {"startSeconds": s.start_s + lead, "endSeconds": s.end_s + lead, "phone": s.phone}
                for s in read_phone_tsv(tsv)
            ]
            clips.append(entry)
    manifest = {"clips": clips, "festivalVoice": FESTIVAL_VOICE, "gridTrackedFrom": "MediaPipe prepare"}
    (out / "manifest.json").write_text(json.dumps(manifest), encoding="utf-8")
    return manifest


def _grid_r(track: dict, clip: dict) -> tuple[float | None, float | None, float | None]:
    """(r at lag 0, best r, its lag s) of the method's opening against the tracked opening on the video frames."""
    from speechface_training.metrics import pearson_r

    times = np.asarray(track["times"], dtype=np.float64)
    values = np.asarray(track["opening"], dtype=np.float64)
    order = np.argsort(times)
    times, values = times[order], values[order]
    tracked = clip["tracked"]
    frame_times = np.asarray(tracked["timesSeconds"])
    truth = np.asarray(tracked["opening"])
    valid = np.asarray(tracked["valid"], dtype=bool)
    best: tuple[float | None, float | None] = (None, None)
    zero: float | None = None
    for lag in np.arange(MIN_LAG_S, MAX_LAG_S + 1e-9, LAG_STEP_S):
        shifted = frame_times + lag  # the method shows frame t's mouth at t + lag
        keep = valid & (shifted >= times[0]) & (shifted <= times[-1])
        if keep.sum() < 10:
            continue
        r = pearson_r(truth[keep], np.interp(shifted[keep], times, values))
        if r is None:
            continue
        if abs(lag) < 1e-9:
            zero = r
        if best[0] is None or r > best[0]:
            best = (r, float(lag))
    return zero, best[0], best[1]


def _pooled_auc(midpoints: list, shift_s: float) -> float | None:
    """Closure AUC pooled over (times, opening, phones) tracks, reading the opening shown at t + shift_s for the
    phone heard at t."""
    from speechface_training.closure import ClosureMetricError, MidpointValues, closure_auc

    try:
        values = [MidpointValues.of(times - shift_s, opening, segments) for times, opening, segments in midpoints]
        return closure_auc(MidpointValues.pooled(values)) if values else None
    except ClosureMetricError:
        return None


def score(manifest_path: Path, series_path: Path, out: Path) -> dict:
    from speechface_training.phones.timing import PhoneSegment

    manifest = json.loads(manifest_path.read_text(encoding="utf-8"))
    clips = {clip["id"]: clip for clip in manifest["clips"]}
    series = json.loads(series_path.read_text(encoding="utf-8"))
    result = {}
    for method, tracks in series.items():
        zero_rs, best_rs, lags, midpoints = [], [], [], []
        for clip_id, track in tracks.items():
            clip = clips[clip_id]
            if len(track["times"]) < 2:
                continue
            if "tracked" in clip:
                zero, best, lag = _grid_r(track, clip)
                if zero is not None:
                    zero_rs.append(zero)
                if best is not None:
                    best_rs.append(best)
                    lags.append(lag)
            if "phones" in clip:
                segments = [PhoneSegment(p["startSeconds"], p["endSeconds"], p["phone"]) for p in clip["phones"]]
                times = np.asarray(track["times"], dtype=np.float64)
                values = np.asarray(track["opening"], dtype=np.float64)
                order = np.argsort(times)
                keep = np.concatenate([[True], np.diff(times[order]) > 0])
                midpoints.append((times[order][keep], values[order][keep], segments))
        lag = float(np.median(lags)) if lags else 0.0

        result[method] = {
            "gridClips": len(zero_rs),
            "mouthOpeningR": float(np.mean(zero_rs)) if zero_rs else None,
            "mouthOpeningBestR": float(np.mean(best_rs)) if best_rs else None,
            "bestLagSeconds": float(np.median(lags)) if lags else None,
            "festivalSentences": len(midpoints),
            "closureAuc": _pooled_auc(midpoints, 0.0),
            "closureAucAtBestLag": _pooled_auc(midpoints, lag),
        }
    out.write_text(json.dumps(result, indent=1), encoding="utf-8")
    return result


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    commands = parser.add_subparsers(dest="command", required=True)
    prep = commands.add_parser("prepare")
    prep.add_argument("--out", type=Path, required=True)
    prep.add_argument("--grid", type=int, default=4)
    prep.add_argument("--librispeech", type=int, default=2)
    prep.add_argument("--festival", type=int, default=4)
    sc = commands.add_parser("score")
    sc.add_argument("--manifest", type=Path, required=True)
    sc.add_argument("--series", type=Path, required=True)
    sc.add_argument("--out", type=Path, required=True)
    args = parser.parse_args(argv)
    try:
        if args.command == "prepare":
            prepare(args.out, grid=args.grid, librispeech=args.librispeech, festival=args.festival)
        else:
            score(args.manifest, args.series, args.out)
    except BenchDataError as error:
        print(f"bench data: {error}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
