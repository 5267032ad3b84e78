"""Compute a preset's audio features for WAV/FLAC files: per-feature summary, optionally a JSON dump."""

from __future__ import annotations

import argparse
from pathlib import Path

from speechface_training.cli import Command


def _add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("audio", type=Path, nargs="+", help="audio files soundfile can read (WAV, FLAC, OGG)")
    parser.add_argument("--preset", choices=["paper", "default"], default="default", help="feature preset")
    parser.add_argument("--out", type=Path, help="folder for NAME.features.json: config, names, raw features")


def _run(args: argparse.Namespace) -> int:
    import numpy as np
    import soundfile

    from speechface_training.atomic import write_json_atomic
    from speechface_training.features import FeatureError, extract_features, feature_names, preset_config
    from speechface_training.golden import encode_array

    config = preset_config(args.preset)
    names = feature_names(config)
    failures = 0
    for path in args.audio:
        try:
            samples, rate_hz = soundfile.read(str(path), dtype="float64", always_2d=True)  # (N, channels)
            features = extract_features(samples.mean(axis=1), float(rate_hz), config)  # (frames, dim)
        except (FeatureError, RuntimeError, OSError) as error:  # soundfile raises RuntimeError on bad files
            print(f"{path}: {error}")
            failures += 1
            continue
        voiced = float(np.mean(features[:, names.index("f0")] > config.pitch.unvoicedValue)) if len(features) else 0
        print(f"{path}: {samples.shape[0] / rate_hz:.2f} s at {rate_hz:g} Hz → {features.shape[0]} frames × "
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
    return 1 if failures else 0


COMMAND = Command(help=__doc__.strip().splitlines()[0], add_arguments=_add_arguments, run=_run)
