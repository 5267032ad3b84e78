"""A small synthetic prepared dataset in `prepare`'s format v1 (video/prepared_dataset.py), for cluster/evaluate tests.

The face alternates between a few mouth shapes; with audio, each frame's loudness follows its mouth opening, so
an energy-driven baseline has something real to fit, and the mean face does not.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from speechface_training.video.prepared_dataset import FAPU_NAMES, FORMAT_NAME, FORMAT_VERSION

FAP_IDS = (3, 4, 5, 31, 48, 51, 52, 53, 54)  # jaw, inner lips, a brow, head pitch, outer lips
# Mouth shapes in FAP units, in FAP_IDS order: closed, open, wide.
SHAPES = np.array(
    [
        [0, 0, 0, 0, 0, 0, 0, 0, 0],
        [400, -150, -350, 20, 0, -160, -380, -40, -40],
        [120, -40, -90, -10, 0, -50, -110, 180, 180],
    ],
    dtype=np.float64,
)
OPENING_OF_SHAPE = np.array([0.0, 1.0, 0.3])  # relative loudness per shape
FPS = 25.0
SAMPLE_RATE_HZ = 16000


def write_synthetic_prepared(
    out_dir: Path,
    *,
    clips: int = 6,
    frames: int = 75,
    splits: tuple[str, ...] = ("train", "train", "train", "train", "test", "test"),
    invalid_frames: tuple[int, ...] = (10, 11),
    with_audio: bool = False,
    seed: int = 0,
) -> list[dict]:
    """Write OUT/manifest.json, OUT/clips/*.npz (and OUT/audio/*.wav); returns the manifest clip entries."""
    rng = np.random.default_rng(seed)
    (out_dir / "clips").mkdir(parents=True, exist_ok=True)
    (out_dir / "audio").mkdir(parents=True, exist_ok=True)
    entries = []
    for index in range(clips):
        name = f"clip{index}"
        shape_of_frame = np.repeat(rng.integers(0, len(SHAPES), size=frames // 5 + 1), 5)[:frames]
        faps = SHAPES[shape_of_frame] + rng.normal(0, 8.0, size=(frames, len(FAP_IDS)))
        valid = np.ones(frames, dtype=bool)
        valid[list(invalid_frames)] = False
        faps[~valid] = np.nan
        times = np.arange(frames) / FPS
        np.savez_compressed(
            out_dir / "clips" / f"{name}.npz",
            faps=faps.astype(np.float32),
            fap_ids=np.asarray(FAP_IDS, dtype=np.int16),
            valid=valid,
            confidence=valid.astype(np.float32),
            rigid_residual_cm=np.where(valid, 0.01, np.nan).astype(np.float32),
            frame_times_s=times,
            fps=np.float64(FPS),
            fapu=np.ones(len(FAPU_NAMES), dtype=np.float32),
            fapu_names=np.asarray(FAPU_NAMES),
            landmarks=np.zeros((frames, 478, 3), dtype=np.float16),
            neutral_landmarks=np.zeros((478, 3), dtype=np.float32),
            neutral_frames=np.arange(3, dtype=np.int32),
            head_rotation_rad=np.zeros((frames, 3), dtype=np.float32),
        )
        if with_audio:
            import soundfile

            samples_per_frame = int(SAMPLE_RATE_HZ / FPS)
            loudness = np.repeat(0.02 + 0.3 * OPENING_OF_SHAPE[shape_of_frame], samples_per_frame)
            tone = np.sin(2 * np.pi * 180.0 * np.arange(loudness.size) / SAMPLE_RATE_HZ)
            noise = rng.normal(0, 0.3, size=loudness.size)
            signal = (loudness * (0.7 * tone + noise)).clip(-1, 1)
            soundfile.write(out_dir / "audio" / f"{name}.wav", signal, SAMPLE_RATE_HZ)
        entries.append(
            {
                "name": name,
                "source": f"{name}.mp4",
                "split": splits[index % len(splits)],
                "frames": frames,
                "valid_frames": int(valid.sum()),
                "fps": FPS,
                "npz": f"clips/{name}.npz",
                "wav": f"audio/{name}.wav",
            }
        )
    manifest = {
        "format": FORMAT_NAME,
        "formatVersion": FORMAT_VERSION,
        "fap_ids": list(FAP_IDS),
        "fapu_names": list(FAPU_NAMES),
        "counts": {"clips": clips},
        "clips": entries,
        "failures": [],
    }
    (out_dir / "manifest.json").write_text(json.dumps(manifest), encoding="utf-8")
    return entries
