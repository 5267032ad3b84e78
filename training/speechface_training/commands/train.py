"""Train a speech-to-FAP model (paper or default) on a prepared dataset; writes checkpoint, run.json, loss/summary.png.

  nice -n 10 python -m speechface_training train --preset default --prepared work/grid-s1 --out work/runs/default
  nice -n 10 python -m speechface_training train --preset paper --prepared work/grid-s1 --out work/runs/paper \\
      --patterns reports/patterns-grid-s1.json
"""

from __future__ import annotations

import argparse
from pathlib import Path

from speechface_training.cli import Command


def add_run_arguments(parser: argparse.ArgumentParser, *, epochs: int, augmented_copies: int,
                      time_budget_s: float) -> None:  # fmt: skip
    """The options every training command (`train`, `phonetic`) takes, with that command's defaults."""
    parser.add_argument("--prepared", type=Path, required=True, help="a folder written by `prepare`")
    parser.add_argument("--out", type=Path, required=True, help="the run folder to write")
    parser.add_argument("--cache", type=Path, help="feature cache folder (default: PREPARED/../cache)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--data-name", help="how the sidecar and model card name the data (default: folder name)")
    parser.add_argument("--epochs", type=int, default=epochs, help="maximum epochs (train: 0 is the preset's)")
    parser.add_argument("--augmented-copies", type=int, default=augmented_copies, help="perturbed copies per clip")
    parser.add_argument("--max-clips", type=int, help="only the first N train clips (N/4 val): quick runs")
    parser.add_argument("--time-budget", type=float, default=time_budget_s, help="seconds of epochs before stopping")


def run_config_arguments(args: argparse.Namespace) -> dict:
    """The training configuration fields that `add_run_arguments`' options set (all but --epochs)."""
    return {
        "seed": args.seed,
        "augmented_copies": args.augmented_copies,
        "max_clips": args.max_clips,
        "time_budget_s": args.time_budget,
        "extra": {"data_name": args.data_name},
    }


def _add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--preset", choices=["paper", "default"], required=True)
    add_run_arguments(parser, epochs=0, augmented_copies=2, time_budget_s=1800.0)
    parser.add_argument("--patterns", type=Path, help="paper: the pattern book from `cluster` (JSON)")
    parser.add_argument("--threads", type=int, default=1, help="torch threads (1 is fastest on a loaded CPU)")


def _run(args: argparse.Namespace) -> int:
    import json

    from speechface_training.summary_figures import write_train_summary
    from speechface_training.train import TrainConfig, train

    config = TrainConfig(preset=args.preset, max_epochs=args.epochs, threads=args.threads, **run_config_arguments(args))
    run = train(config, args.prepared, args.out, patterns_path=args.patterns, cache_dir=args.cache)
    write_train_summary(run, args.out)
    print(json.dumps({"metrics": run["metrics"], "seconds": run["seconds"]}, indent=2))
    print(f"wrote {args.out}/checkpoint.pt, run.json, loss.png, summary.png")
    return 0


COMMAND = Command(help=__doc__.strip().splitlines()[0], add_arguments=_add_arguments, run=_run)
