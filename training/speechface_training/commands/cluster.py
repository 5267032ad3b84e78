"""Find the face patterns of a prepared dataset with ISODATA: the paper's Table 1 sweep, pattern book, labels, gallery.

Writes into --out: patterns.json (the pattern book: centroids [patterns, FAPs] in FAP units, FAP numbers, counts,
parameters), labels.json (the nearest pattern of every frame of every prepared clip, -1 where invalid, at the
clip's video frame rate), table1.md / table1.json / table1.png (the sweep) and gallery.png (the patterns as faces).
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from speechface_training.cli import Command


def _add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--prepared", required=True, type=Path, help="a folder written by `prepare`")
    parser.add_argument("--out", required=True, type=Path, help="folder for the pattern book, labels and report")
    parser.add_argument(
        "--faps", type=int, nargs="+", default=None, help="FAP numbers to cluster (default: every translation FAP)"
    )
    parser.add_argument("--split", default="train", help="the split whose frames are clustered (default: train)")
    parser.add_argument("--min-samples", type=int, nargs="+", default=None, help="Table 1 rows (default 32 20 10 5 3)")
    parser.add_argument("--split-parameters", type=float, nargs="+", default=None, help="P grid (default 0.5 0.75 1)")
    parser.add_argument("--merge-parameters", type=float, nargs="+", default=None, help="C grid (default 1 1.25 1.5)")
    parser.add_argument("--expected-classes", type=int, default=64, help="ISODATA's K (default 64, as the paper)")
    parser.add_argument("--max-iterations", type=int, default=200, help="default 200, as the paper")
    parser.add_argument("--sample-frames", type=int, default=6200, help="frames clustered (default 6200, the paper)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--name", default=None, help="data name in the report titles (default: the folder name)")


def _run(args: argparse.Namespace) -> int:
    from speechface_training.atomic import write_json_atomic
    from speechface_training.cluster import (
        ClusterError,
        SweepConfig,
        choose_row,
        default_cluster_faps,
        fap_columns,
        label_frames,
        pattern_book,
        run_sweep,
        subsample_rows,
        sweep_config_json,
        table_rows,
    )
    from speechface_training.cluster_report import write_sweep_report
    from speechface_training.metrics import error_square, rms_frame_error
    from speechface_training.pattern_gallery import draw_gallery
    from speechface_training.video import PreparedDatasetError, iter_prepared, read_manifest

    defaults = SweepConfig()
    config = SweepConfig(
        min_samples_rows=tuple(args.min_samples or defaults.min_samples_rows),
        split_parameters=tuple(args.split_parameters or defaults.split_parameters),
        merge_parameters=tuple(args.merge_parameters or defaults.merge_parameters),
        expected_classes=args.expected_classes,
        max_iterations=args.max_iterations,
        sample_frames=args.sample_frames,
        seed=args.seed,
    )
    try:
        manifest = read_manifest(args.prepared)
        available = [int(fap) for fap in manifest["fap_ids"]]
        fap_ids = list(args.faps) if args.faps else default_cluster_faps(available)
        columns = fap_columns(available, fap_ids)
        splits = {clip.get("split") for clip in manifest["clips"]}
        split = args.split if args.split in splits else None
        if split is None:
            print(f"cluster: no clip is in split {args.split!r}; clustering the frames of every clip")
        clips = list(iter_prepared(args.prepared))
        train_clips = [clip for clip in clips if split is None or clip.split == split]
        train_frames = np.concatenate([clip.faps[clip.valid][:, columns] for clip in train_clips]).astype(np.float64)
        if len(train_frames) < max(config.min_samples_rows):
            raise ClusterError(
                f"{args.prepared} has {len(train_frames)} valid {args.split} frames: too few to cluster; "
                "prepare more videos"
            )
        samples = subsample_rows(train_frames, config.sample_frames, seed=config.seed)
        started = time.perf_counter()
        runs, results = run_sweep(samples, config)
        elapsed_s = time.perf_counter() - started
        rows = table_rows(runs, config)
        chosen = choose_row(rows, config)
    except (ClusterError, PreparedDatasetError) as error:
        print(f"cluster: {error}")
        return 2

    result = results[(chosen["min_samples_per_class"], chosen["split_parameter"], chosen["merge_parameter"])]
    data = {
        "name": args.name or args.prepared.name,
        "prepared": str(args.prepared),
        "split": split or "all",
        "clips": len(train_clips),
        "frames_available": int(len(train_frames)),
        "frames_clustered": int(len(samples)),
        "faps_count": len(fap_ids),
        "sweep_seconds": round(elapsed_s, 1),
    }
    book = pattern_book(
        result,
        fap_ids,
        parameters={
            **{key: chosen[key] for key in ("min_samples_per_class", "split_parameter", "merge_parameter")},
            "expected_classes": config.expected_classes,
            "max_iterations": config.max_iterations,
            "seed": config.seed,
            "sweep": sweep_config_json(config),
        },
        data=data,
        errors={},
    )
    centroids = np.asarray(book["centroids"], dtype=np.float64)
    train_labels = label_frames(train_frames, np.ones(len(train_frames), dtype=bool), centroids)
    book["errors"] = {
        "error_square_clustered_frames": chosen["error_square"],
        "error_square_all_frames": error_square(train_frames, centroids[train_labels]),
        "rms_frame_error_fap_all_frames": rms_frame_error(train_frames, centroids[train_labels]),
    }

    args.out.mkdir(parents=True, exist_ok=True)
    write_json_atomic(args.out / "patterns.json", book)  # train reads it: never half a pattern book
    labels = {
        "format": "speechface-pattern-labels",
        "formatVersion": 1,
        "patterns": "patterns.json",
        "clips": {
            clip.name: {
                "split": clip.split,
                "fps": clip.fps,
                "labels": label_frames(clip.faps[:, columns], clip.valid, centroids).tolist(),
            }
            for clip in clips
        },
    }
    write_json_atomic(args.out / "labels.json", labels, indent=None)
    write_sweep_report(args.out, runs=runs, rows=rows, chosen=chosen, config=config, data=data)
    draw_gallery(
        args.out / "gallery.png",
        fap_ids,
        centroids,
        book["counts"],
        title=f"{len(centroids)} FAP patterns of {data['name']} (ISODATA; displacements x2; red: lips, grey: neutral)",
    )
    print(f"cluster: {len(runs)} ISODATA runs in {elapsed_s:.1f} s; chose {len(centroids)} patterns")
    for row in rows:
        print(f"  min {row['min_samples_per_class']:>3}: {row['classes']:>3} classes, error {row['error_square']:.4f}")
    print(f"cluster: wrote {args.out}/patterns.json, labels.json, table1.md/.json/.png, gallery.png")
    return 0


COMMAND = Command(help=__doc__.strip().splitlines()[0], add_arguments=_add_arguments, run=_run)
