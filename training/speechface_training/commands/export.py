"""Export a trained run (or a random-weight fixture) as NAME.onnx + NAME.json, the model contract's two files.

export --run RUN_DIR --out public/models --name default     a run written by `train`
export --random-fixture paper --out tests/fixtures/models   random weights, real sidecar: for runtime tests
export --model-goldens tests/fixtures/golden                fixture-model outputs on the golden signals
"""

from __future__ import annotations

import argparse
from pathlib import Path

from speechface_training.cli import Command


def _add_arguments(parser: argparse.ArgumentParser) -> None:
    source = parser.add_mutually_exclusive_group(required=True)
    source.add_argument("--run", dest="run_dir", type=Path, help="a training output folder (checkpoint.pt + run.json)")
    source.add_argument("--random-fixture", choices=["paper", "default"], help="write random-<preset> instead")
    source.add_argument(
        "--model-goldens",
        type=Path,
        metavar="GOLDEN_DIR",
        help="write model-<preset>-<signal>.json from the fixture models and the golden signals",
    )
    parser.add_argument("--out", type=Path, help="folder for NAME.onnx and NAME.json")
    parser.add_argument("--name", help="file stem (default: the preset for --run, random-<preset> for fixtures)")
    parser.add_argument("--metrics", type=Path, help="a JSON file of test-split metrics to put in the sidecar")
    parser.add_argument("--fixtures", type=Path, default=Path("tests/fixtures/models"),
                        help="where the fixture models are, for --model-goldens")  # fmt: skip


def _run(args: argparse.Namespace) -> int:
    import json

    from speechface_training import export

    if args.model_goldens is not None:
        for path in export.write_model_goldens(args.model_goldens, fixtures_dir=args.fixtures):
            print(f"wrote {path}")
        return 0
    if args.out is None:
        raise SystemExit("export: --out DIR is required with --run and --random-fixture")
    if args.random_fixture is not None:
        model, description = export.random_fixture(args.random_fixture)
        if args.name:
            description = export.renamed(description, args.name)
    else:
        metrics = json.loads(args.metrics.read_text(encoding="utf-8")) if args.metrics else None
        model, description = export.from_run(args.run_dir, name=args.name, metrics=metrics)
    onnx_path, json_path = export.export_model(model, description, args.out)
    print(f"wrote {onnx_path} ({onnx_path.stat().st_size / 1024:.1f} KiB) and {json_path}")
    return 0


COMMAND = Command(help=__doc__.strip().splitlines()[0], add_arguments=_add_arguments, run=_run)
