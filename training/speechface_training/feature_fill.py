"""Fill a prepared dataset's feature cache before training (`features --prepared DIR`): every (clip, augmentation)
entry that `train --preset P` reads, so that train starts at once.

The entries are exactly those `train` would compute and where it looks for them (`dataset.FeatureCache` under
`CACHE/features/<config hash>/`, the same clips, the same augmentations drawn from the same seed, computed by the
same `dataset.clip_features`). An engine (`engine.py`: serial, processes or Ray) computes them; this process writes
each one as it arrives, atomically, so an interrupted fill resumes where it stopped, under any engine. Workers read
the clips' audio from the prepared folder (on a cluster: a path every node can read).
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from speechface_training.dataset import Augmentation, FeatureCache, clip_features, draw_augmentations
from speechface_training.engine import EngineSettings, run_tasks


@dataclass(frozen=True)
class FeatureFill:
    directory: Path  # the cache's folder for this feature configuration
    computed: int  # entries computed by this run
    cached: int  # entries already whole in the cache
    recomputed: int  # of `computed`: entries that were present but did not load whole
    wall_time_s: float


def train_entries(
    prepared_dir: Path, *, preset: str, augmented_copies: int, seed: int
) -> list[tuple[dict, Augmentation]]:
    """(manifest clip entry, augmentation) of every cache entry `train --preset P --augmented-copies N --seed S`
    reads: its train clips clean and (default preset) with N perturbed copies, its validation clips clean."""
    from speechface_training.train import split_clips  # train's own split (manifest splits, or the name hash)
    from speechface_training.video import read_manifest

    train, val = split_clips(read_manifest(prepared_dir), None)
    perturbed = draw_augmentations(augmented_copies, seed=seed + 1) if preset != "paper" else []
    augmentations = [Augmentation(), *perturbed]
    return [(entry, aug) for entry in train for aug in augmentations] + [(entry, Augmentation()) for entry in val]


def _features_task(job: tuple[str, Augmentation, str]) -> np.ndarray:
    """Task: the (F, D) float32 raw features of one prepared clip (its npz path) under one augmentation."""
    from speechface_training.features import extract_features_at_rate
    from speechface_training.features.config import preset_config
    from speechface_training.video import load_prepared_clip

    npz_path, augmentation, preset = job
    config = preset_config(preset)
    samples, rate_hz = load_prepared_clip(npz_path).load_audio()

    def extract(resampled: np.ndarray) -> np.ndarray:
        return extract_features_at_rate(resampled, config)

    features = clip_features(
        samples, rate_hz, augmentation, feature_rate_hz=float(config.to_dict()["sampleRateHz"]), extract=extract
    )
    return np.asarray(features, dtype=np.float32)


def fill_feature_cache(
    prepared_dir: Path,
    *,
    preset: str = "default",
    cache_dir: Path | None = None,
    augmented_copies: int = 2,
    seed: int = 0,
    engine: EngineSettings | None = None,
    progress: bool = True,
) -> FeatureFill:
    """Compute every missing entry of `train_entries` into the cache train uses (default: PREPARED/../cache)."""
    from speechface_training.features.config import preset_config
    from speechface_training.progress import progress_bar

    started = time.perf_counter()
    prepared_dir = Path(prepared_dir)
    cache = FeatureCache(cache_dir or prepared_dir.parent / "cache", preset_config(preset).to_dict())
    wanted = train_entries(prepared_dir, preset=preset, augmented_copies=augmented_copies, seed=seed)
    todo = [(entry, aug) for entry, aug in wanted if cache.load(entry["name"], aug.key()) is None]
    jobs = [(str(prepared_dir / entry["npz"]), aug, preset) for entry, aug in todo]
    tasks = run_tasks(_features_task, jobs, engine=engine or EngineSettings())
    total, cached = len(wanted), len(wanted) - len(todo)
    with progress_bar(total=total, initial=cached, desc="features", unit="entry", enabled=progress) as bar:
        try:
            for index, features in tasks:
                entry, aug = todo[index]
                cache.put(entry["name"], aug.key(), features)
                bar.update(1)
        finally:
            tasks.close()
    return FeatureFill(
        directory=cache.directory,
        computed=len(todo),
        cached=cached,
        recomputed=cache.recomputed,
        wall_time_s=time.perf_counter() - started,
    )
