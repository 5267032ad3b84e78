"""Track faces in a folder of talking-face videos and write MPEG-4 FAPs, landmarks and audio per clip.

Exit status: 0 when every file prepared, 1 when any failed (each is listed with its failure code and reason, the
others are prepared), 2 for a usage error (no such folder, no video files, a bad split file).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from speechface_training.cli import Command
from speechface_training.engine import add_engine_arguments


def _add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--videos", type=Path, required=True, help="folder of mp4/webm/mkv/mpg/avi/mov files")
    parser.add_argument("--out", type=Path, required=True, help="output folder (manifest.json, clips/, audio/)")
    parser.add_argument("--workers", type=int, default=1, help="worker processes (default 1; one per core)")
    parser.add_argument(
        "--split",
        type=Path,
        default=None,
        help="TSV `clip<TAB>split` (default: split.tsv beside or inside the videos folder, if present)",
    )
    parser.add_argument("--retry-failed", action="store_true", help="retry files that failed before")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    add_engine_arguments(parser)


def _run(args: argparse.Namespace) -> int:
    from speechface_training.engine import EngineError, engine_from_args
    from speechface_training.prepare import PrepareError, prepare_folder

    if args.workers < 1:
        print(f"--workers must be at least 1, got {args.workers}", file=sys.stderr)
        return 2
    try:
        engine = engine_from_args(args)
        result = prepare_folder(
            args.videos,
            args.out,
            workers=args.workers,
            split_file=args.split,
            retry_failed=args.retry_failed,
            progress=not args.no_progress,
            engine=engine,
        )
    except (PrepareError, EngineError) as error:
        print(f"prepare: {error}", file=sys.stderr)
        return 2
    counts = result.manifest["counts"]
    print(
        f"prepared {counts['clips']} clips ({result.prepared_now} now, {result.cached} from the cache), "
        f"{counts['valid_frames']}/{counts['frames']} frames valid, {counts['failures']} failures, "
        f"{result.wall_time_s:.1f} s → {args.out / 'manifest.json'}"
    )
    failures = result.manifest["failures"]
    if failures:
        print(
            f"prepare: {len(failures)} of {len(failures) + counts['clips']} files failed (also listed in "
            f"{args.out / 'README.md'}):",
            file=sys.stderr,
        )
    for failure in failures:
        print(f"  failed {failure['source']} ({failure['code']}): {failure['reason']}", file=sys.stderr)
    return 1 if failures else 0


COMMAND = Command(help=__doc__.strip().splitlines()[0], add_arguments=_add_arguments, run=_run)
