"""The prepared-dataset format that `prepare` writes and every later stage reads (format version 1).

Layout of an output folder `OUT/`:

    OUT/manifest.json        the index: format, version, settings, fap_ids, counts, clips, failures
    OUT/README.md            what is in the folder, with its counts (rewritten on every run)
    OUT/clips/NAME.npz       the per-frame tracks of one clip (arrays below)
    OUT/clips/NAME.json      the clip's manifest entry plus its cache key (settings hash, source size and mtime)
    OUT/audio/NAME.wav       the clip's audio: mono (channels averaged), the original sample rate, 16-bit PCM
    OUT/failures/NAME.json   why a file could not be prepared (cached like a clip; `--retry-failed` retries)

`NAME` is the video's file name without its extension (two videos differing only in extension are an error).

`manifest.json`:

    {
      "format": "speechface-prepared", "formatVersion": 1, "packageVersion": "0.1.0",
      "settings": {...},                  # PrepareSettings as JSON; its hash is the cache key
      "fap_ids": [3, 4, ...],             # FAP numbers, the column order of every clip's `faps`
      "fapu_names": ["IRISD0", "ES0", "ENS0", "MNS0", "MW0"],
      "counts": {"clips": N, "frames": N, "valid_frames": N, "failures": N, "by_split": {"train": N, ...}},
      "fapu_across_clips": {"IRISD0": {"p5_cm", "median_cm", "p95_cm"}, ...},
      "run": {"started_utc", "workers", "prepared_now", "cached", "wall_time_s", "frames_per_second", ...},
      "earlier_runs": [...],              # earlier runs' "run", so a cached re-run keeps the real timing
      "clips": [ {"name", "source", "split", "frames", "valid_frames", "fps", "duration_s",
                  "audio_sample_rate_hz", "audio_samples", "fapu": {"IRISD0": cm, ...},
                  "neutral_method", "neutral_frame_count", "median_confidence", "npz", "wav"} ],
      "failures": [ {"source", "code", "reason"} ]   # code: no_audio | no_video | no_face | several_faces |
                                                     #       variable_frame_rate | corrupt | too_few_frames | error
    }

`split` is "train" / "val" / "test" from GRID's `split.tsv` (columns `clip`, `split`) when one is found in the
videos folder's parent or given with `--split`; otherwise null.

`clips/NAME.npz` (T = video frames, F = len(fap_ids)):

    faps             float32 (T, F)   MPEG-4 FAP values in FAP units (FAPU0/1024 steps; 1e-5 rad for rotations),
                                      relative to the clip's neutral face; NaN where valid is False
    fap_ids          int16   (F,)     FAP numbers of the columns
    valid            bool    (T,)     a face was tracked on this frame; other frames are masked, never invented
    confidence       float32 (T,)     in [0, 1]: how well the rigid landmarks fit the canonical face (0 if invalid)
    rigid_residual_cm float32 (T,)    weighted RMS residual of the pose fit on the rigid landmarks, cm; NaN if invalid
    frame_times_s    float64 (T,)     presentation time of each frame, seconds, on the audio's clock:
                                      t = 0 is the first sample of audio/NAME.wav
    fps              float64 ()       nominal frame rate, Hz (constant-frame-rate videos only)
    fapu             float32 (5,)     IRISD0, ES0, ENS0, MNS0, MW0 in cm (canonical-face units), on the neutral face
    fapu_names       str     (5,)
    landmarks        float16 (T, 478, 3)  MediaPipe face-mesh landmarks with head pose removed: in the canonical
                                      face's frame and units (cm; +x the face's left, +y up, +z forward);
                                      NaN where valid is False
    neutral_landmarks float32 (478, 3) the clip's neutral face in the same frame (FAPs are displacements from it)
    neutral_frames   int32   (K,)     frame indices whose median is the neutral face
    head_rotation_rad float32 (T, 3)  pitch (+down), yaw (+left), roll (+right) of the head relative to the
                                      neutral frames' pose, radians (= FAP 48-50 x 1e-5); NaN if invalid

Use `load_prepared_clip(path)` and `iter_prepared(out_dir, split=...)` rather than reading the files by hand.
"""

from __future__ import annotations

import json
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import numpy as np

FORMAT_NAME = "speechface-prepared"
FORMAT_VERSION = 1
FAPU_NAMES: tuple[str, ...] = ("IRISD0", "ES0", "ENS0", "MNS0", "MW0")
LANDMARK_COUNT = 478
FAILURE_CODES: tuple[str, ...] = (
    "no_audio",
    "no_video",
    "no_face",
    "several_faces",
    "variable_frame_rate",
    "corrupt",
    "too_few_frames",
    "error",
)


class PreparedDatasetError(Exception):
    """A prepared dataset or clip is missing, of another format version, or inconsistent."""


@dataclass(frozen=True)
class PreparedClip:
    """One prepared clip; arrays as in the module docstring."""

    name: str
    split: str | None
    faps: np.ndarray  # (T, F) float32, FAP units, NaN where invalid
    fap_ids: np.ndarray  # (F,) int16
    valid: np.ndarray  # (T,) bool
    confidence: np.ndarray  # (T,) float32 in [0, 1]
    rigid_residual_cm: np.ndarray  # (T,) float32, cm
    frame_times_s: np.ndarray  # (T,) float64, s on the audio clock
    fps: float  # Hz
    fapu: dict[str, float]  # FAPU0 values, cm
    landmarks: np.ndarray  # (T, 478, 3) float16, cm, pose removed
    neutral_landmarks: np.ndarray  # (478, 3) float32, cm
    neutral_frames: np.ndarray  # (K,) int32
    head_rotation_rad: np.ndarray  # (T, 3) float32, pitch/yaw/roll
    wav_path: Path

    def fap_column(self, fap: int) -> np.ndarray:
        """The (T,) track of one FAP number; raises KeyError naming the FAPs present if absent."""
        matches = np.flatnonzero(self.fap_ids == fap)
        if matches.size == 0:
            raise KeyError(f"FAP {fap} is not in this clip; it has {self.fap_ids.tolist()}")
        return self.faps[:, int(matches[0])]

    def load_audio(self) -> tuple[np.ndarray, int]:
        """The clip's audio as float32 (N,) samples in [-1, 1] and its sample rate in Hz."""
        import soundfile

        samples, sample_rate_hz = soundfile.read(str(self.wav_path), dtype="float32", always_2d=False)
        return samples, int(sample_rate_hz)


def read_manifest(out_dir: str | Path) -> dict:
    """The manifest of a prepared dataset; raises PreparedDatasetError if absent or of another format."""
    path = Path(out_dir) / "manifest.json"
    if not path.is_file():
        raise PreparedDatasetError(
            f"{path} does not exist: run `python -m speechface_training prepare --videos DIR --out {out_dir}` first"
        )
    manifest = json.loads(path.read_text(encoding="utf-8"))
    if manifest.get("format") != FORMAT_NAME or manifest.get("formatVersion") != FORMAT_VERSION:
        raise PreparedDatasetError(
            f"{path} is format {manifest.get('format')!r} version {manifest.get('formatVersion')!r}; "
            f"this code reads {FORMAT_NAME!r} version {FORMAT_VERSION}: prepare the videos again"
        )
    return manifest


def load_prepared_clip(path: str | Path, *, split: str | None = None) -> PreparedClip:
    """Load `clips/NAME.npz` (its wav is `../audio/NAME.wav`)."""
    npz_path = Path(path)
    if not npz_path.is_file():
        raise PreparedDatasetError(f"prepared clip {npz_path} does not exist")
    with np.load(npz_path, allow_pickle=False) as data:
        arrays = {key: data[key] for key in data.files}
    fapu_values = arrays["fapu"].astype(float)
    return PreparedClip(
        name=npz_path.stem,
        split=split,
        faps=arrays["faps"],
        fap_ids=arrays["fap_ids"],
        valid=arrays["valid"],
        confidence=arrays["confidence"],
        rigid_residual_cm=arrays["rigid_residual_cm"],
        frame_times_s=arrays["frame_times_s"],
        fps=float(arrays["fps"]),
        fapu={str(name): float(value) for name, value in zip(arrays["fapu_names"], fapu_values, strict=True)},
        landmarks=arrays["landmarks"],
        neutral_landmarks=arrays["neutral_landmarks"],
        neutral_frames=arrays["neutral_frames"],
        head_rotation_rad=arrays["head_rotation_rad"],
        wav_path=npz_path.parent.parent / "audio" / f"{npz_path.stem}.wav",
    )


def iter_prepared(out_dir: str | Path, split: str | None = None) -> Iterator[PreparedClip]:
    """Yield the prepared clips of `out_dir` in manifest order; with `split`, only that split's clips."""
    manifest = read_manifest(out_dir)
    if split is not None:
        known = {clip.get("split") for clip in manifest["clips"]}
        if split not in known:
            raise PreparedDatasetError(
                f"no clip of {out_dir} is in split {split!r}; the splits present are {sorted(map(str, known))}"
            )
    for clip in manifest["clips"]:
        if split is None or clip.get("split") == split:
            yield load_prepared_clip(Path(out_dir) / clip["npz"], split=clip.get("split"))
