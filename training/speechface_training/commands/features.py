"""Compute a preset's audio features for WAV/FLAC files: per-feature summary, optionally a JSON dump; or fill a
prepared dataset's feature cache for `train`.

`features AUDIO...` summarises each file (and writes NAME.features.json with --out). `features --prepared DIR`
computes every feature-cache entry that `train --preset P` would (its train clips clean and perturbed, its
validation clips clean) into the cache train reads (--cache, default DIR/../cache), skipping whole entries, so
train starts at once and an interrupted fill resumes; `--engine ray` runs the clips as Ray tasks.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from speechface_training.cli import Command
from speechface_training.engine import add_engine_arguments


def _add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("audio", type=Path, nargs="*", help="audio files soundfile can read (WAV, FLAC, OGG)")
    parser.add_argument("--preset", choices=["paper", "default"], default="default", help="feature preset")
    parser.add_argument("--out", type=Path, help="folder for NAME.features.json: config, names, raw features")
    parser.add_argument("--prepared", type=Path, default=None, help="fill this prepared dataset's feature cache")
    parser.add_argument("--cache", type=Path, default=None, help="--prepared: cache folder (default DIR/../cache)")
    parser.add_argument("--augmented-copies", type=int, default=2, help="--prepared: as train's (default 2)")
    parser.add_argument("--seed", type=int, default=0, help="--prepared: train's --seed (draws the augmentations)")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    add_engine_arguments(parser)


def _fill(args: argparse.Namespace) -> int:
    from speechface_training.dataset import DatasetError
    from speechface_training.engine import EngineError, engine_from_args
    from speechface_training.feature_fill import fill_feature_cache
    from speechface_training.video.prepared_dataset import PreparedDatasetError

    try:
        run = fill_feature_cache(
            args.prepared,
            preset=args.preset,
            cache_dir=args.cache,
            augmented_copies=args.augmented_copies,
            seed=args.seed,
            engine=engine_from_args(args),
            progress=not args.no_progress,
        )
    except (DatasetError, EngineError, PreparedDatasetError) as error:
        print(f"features: {error}")
        return 2
    print(
        f"features: {run.computed} entries computed ({run.recomputed} of them were not whole), {run.cached} cached, "
        f"{run.wall_time_s:.1f} s → {run.directory}"
    )
    return 0


def _file_features(job: tuple[str, str]):
    """Task: (features (frames, dim), sample count, rate in Hz) of one audio file (channels averaged), or the reason
    it cannot be read as a string (soundfile raises RuntimeError on bad files)."""
    import soundfile

    from speechface_training.features import FeatureError, extract_features, preset_config

    path, preset = job
    try:
        samples, rate_hz = soundfile.read(path, dtype="float64", always_2d=True)  # (N, channels)
        features = extract_features(samples.mean(axis=1), float(rate_hz), preset_config(preset))  # (frames, dim)
    except (FeatureError, RuntimeError, OSError) as error:
        return str(error)
    return features, samples.shape[0], rate_hz


def _report_file(path: Path, result, args: argparse.Namespace, config, names: list[str]) -> bool:
    """Print one file's summary (and write its JSON with --out); False when it could not be read."""
    import numpy as np

    from speechface_training.atomic import write_json_atomic
    from speechface_training.golden import encode_array

    if isinstance(result, str):
        print(f"{path}: {result}")
        return False
    features, sample_count, rate_hz = result
    voiced = float(np.mean(features[:, names.index("f0")] > config.pitch.unvoicedValue)) if len(features) else 0
    print(f"{path}: {sample_count / rate_hz:.2f} s at {rate_hz:g} Hz → {features.shape[0]} frames × "
          f"{features.shape[1]} ({args.preset}), voiced {voiced:.0%}")  # fmt: skip
    for index, name in enumerate(names):
        column = features[:, index]
        if column.size:
            print(f"  {name:>8}  mean {column.mean():9.3f}  std {column.std():8.3f}  "
                  f"min {column.min():9.3f}  max {column.max():9.3f}")  # fmt: skip
    if args.out is not None:
        args.out.mkdir(parents=True, exist_ok=True)
        record = {"source": str(path), "features": config.to_dict(), "featureNames": names,
                  "raw": encode_array(features)}  # fmt: skip
        write_json_atomic(args.out / f"{path.stem}.features.json", record, indent=None)
    return True


def _run(args: argparse.Namespace) -> int:
    if args.prepared is not None:
        return _fill(args)
    if not args.audio:
        print("features: give audio files, or --prepared DIR to fill its feature cache")
        return 2
    from speechface_training.engine import EngineError, engine_from_args, in_order, run_tasks
    from speechface_training.features import feature_names, preset_config

    config = preset_config(args.preset)
    names = feature_names(config)
    failures = 0
    jobs = [(str(path), args.preset) for path in args.audio]
    try:
        # printed in the order given, each as soon as it and the files before it are done
        for index, result in in_order(run_tasks(_file_features, jobs, engine=engine_from_args(args))):
            failures += not _report_file(args.audio[index], result, args, config, names)
    except EngineError as error:
        print(f"features: {error}")
        return 2
    return 1 if failures else 0


COMMAND = Command(help=__doc__.strip().splitlines()[0], add_arguments=_add_arguments, run=_run)
