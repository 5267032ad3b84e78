"""Export a trained run (or a random-weight fixture) as NAME.onnx + NAME.json, the model contract's two files.

export --run RUN_DIR --out public/models --name default     a run written by `train`
export --random-fixture paper --out tests/fixtures/models   random weights, real sidecar: for runtime tests
export --model-goldens tests/fixtures/golden                fixture-model outputs on the golden signals
"""

from __future__ import annotations

import argparse
import json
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
    parser.add_argument("--evaluation", type=Path, help="evaluate's evaluation.json: test figures for sidecar + card")
    parser.add_argument("--card", action="store_true", help="also write the model card NAME.md")
    parser.add_argument("--robustness", type=Path, help="robustness.py's JSON, for the model card")
    parser.add_argument("--fixtures", type=Path, default=Path("tests/fixtures/models"),
                        help="where the fixture models are, for --model-goldens")  # fmt: skip


def _run(args: argparse.Namespace) -> int:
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
        metrics = None
        if args.evaluation:
            evaluation = json.loads(args.evaluation.read_text(encoding="utf-8"))
            metrics = export.metrics_from_evaluation(evaluation, args.name or json.loads(
                (args.run_dir / "run.json").read_text(encoding="utf-8"))["preset"])  # fmt: skip
        model, description = export.from_run(args.run_dir, name=args.name, metrics=metrics)
    onnx_path, json_path = export.export_model(model, description, args.out)
    print(f"wrote {onnx_path} ({onnx_path.stat().st_size / 1024:.1f} KiB) and {json_path}")
    if args.random_fixture is None:  # fixtures stay deterministic files; real models record their cost
        cost = export.benchmark_onnx(
            onnx_path, window_frames=description.window_frames, feature_dimension=len(description.feature_names)
        )
        print(f"cost per output frame: median {cost['msPerFrameMedian']} ms, p90 {cost['msPerFrameP90']} ms")
        from speechface_training.atomic import write_text_atomic
        from speechface_training.sidecar import read_sidecar, sidecar_json_text

        sidecar = dict(read_sidecar(json_path).json)
        sidecar["metrics"] = {**sidecar.get("metrics", {}), "runtimeCost": cost}  # measured here, on this machine
        write_text_atomic(json_path, sidecar_json_text(sidecar))
        if args.card:
            robustness = json.loads(args.robustness.read_text(encoding="utf-8")) if args.robustness else None
            limits = export.KNOWN_LIMITS[description.preset]
            print(f"wrote {export.write_model_card(json_path, limits=limits, robustness=robustness)}")
    return 0


COMMAND = Command(help=__doc__.strip().splitlines()[0], add_arguments=_add_arguments, run=_run)
