"""Write the golden vectors for the TypeScript tests: audio features (every preset × fixture signal) and the shipped
models' FAP frames (every sidecar in public/models × speech and silence)."""

from __future__ import annotations

import argparse
from pathlib import Path

from speechface_training.cli import Command


def _add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--out", type=Path, required=True, help="output folder, e.g. tests/fixtures/golden")
    parser.add_argument("--models", type=Path, help="the shipped models' folder (default: public/models)")


def _run(args: argparse.Namespace) -> int:
    from speechface_training.golden import SHIPPED_MODELS_DIR, write_goldens, write_shipped_goldens

    paths = write_goldens(args.out)
    paths += write_shipped_goldens(args.out, models_dir=args.models or SHIPPED_MODELS_DIR)
    total_bytes = sum(path.stat().st_size for path in paths)
    for path in paths:
        print(f"{path}  {path.stat().st_size / 1024:.0f} KiB")
    print(f"golden: {len(paths)} files, {total_bytes / 1024:.0f} KiB in {args.out}")
    return 0


COMMAND = Command(help=__doc__.strip().splitlines()[0], add_arguments=_add_arguments, run=_run)
