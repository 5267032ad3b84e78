"""Face patterns from prepared FAP tracks: the paper's ISODATA sweep (its Table 1), the choice of the pattern count,
the pattern book and per-frame labels.

Choices written down (the paper leaves them open):
- FAPs clustered: by default every translation FAP of the prepared data (FAPU-based units); the rotation FAPs in
  1e-5 rad (eyeballs 23-26, head 48-50) are left out, since a head turn is not a face shape and its units are not
  commensurable with FAPU steps. `--faps` chooses others.
- Frames: the valid frames of the `train` split (all clips when the data has no split); the paper clustered 6,200
  frames, so we draw 6,200 (`sample_frames`) of them uniformly without replacement with a fixed seed.
- Table 1: for each minimum class size (32, 20, 10, 5, 3) ISODATA runs on a grid of P in [0.5, 1] and C in [1, 1.5]
  (the paper "tuned the other parameters by hand" within those ranges); the row reports the lowest-error run among
  those with at most `max_patterns` classes (32: the paper's 5 binary outputs code at most 32 patterns; the row
  falls back to the lowest-error run overall, marked not codable, when every run has more), and the spread of
  class counts and errors over the grid. Every run is in the JSON and the plot.
- The choice, as the paper made it: it saw rows 3-5 "differ little, the curve flattens" and took 29, the row of
  lowest error (row 5, 33 classes, cannot be coded in 5 bits). So we take the codable row of lowest error; applied
  to the paper's own Table 1 this rule gives its 29 (a test checks it).
- Errors are equation (1) (`metrics.error_square`) of the clustered frames against their class centres, and the
  same on all train frames mapped to their nearest pattern.
"""

from __future__ import annotations

import csv
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from importlib import resources
from pathlib import Path

import numpy as np

from speechface_training.isodata import IsodataConfig, IsodataResult, isodata
from speechface_training.metrics import error_square, nearest_pattern, rms_frame_error

PATTERN_BOOK_FORMAT = "speechface-patterns"
PATTERN_BOOK_VERSION = 1


class ClusterError(ValueError):
    """Data or options `cluster` cannot work with; the message names the problem and the fix."""


@dataclass(frozen=True)
class SweepConfig:
    min_samples_rows: tuple[int, ...] = (32, 20, 10, 5, 3)  # the paper's Table 1 rows
    split_parameters: tuple[float, ...] = (0.5, 0.75, 1.0)  # P grid, the paper's [0.5, 1]
    merge_parameters: tuple[float, ...] = (1.0, 1.25, 1.5)  # C grid, the paper's [1, 1.5]
    expected_classes: int = 64  # K, as the paper
    max_iterations: int = 200  # as the paper
    sample_frames: int = 6200  # frames clustered, as the paper
    max_patterns: int = 32  # the paper's 5 output bits code at most 32 patterns
    seed: int = 0  # subsampling and initial centres


def rotation_fap_ids() -> frozenset[int]:
    """FAP numbers measured in AU (1e-5 rad), from the reference faps.tsv."""
    text = resources.files("speechface_training").joinpath("reference", "faps.tsv").read_text(encoding="utf-8")
    return frozenset(
        int(row["fap"]) for row in csv.DictReader(text.splitlines(), delimiter="\t") if row["fapu"] == "AU"
    )


def default_cluster_faps(available: Sequence[int]) -> list[int]:
    """The prepared FAPs `cluster` uses by default: all but the rotations (see the module docstring)."""
    rotations = rotation_fap_ids()
    return [int(fap) for fap in available if int(fap) not in rotations]


def fap_columns(available: Sequence[int], wanted: Sequence[int]) -> np.ndarray:
    """Column index (len(wanted),) of each wanted FAP in `available`; ClusterError names the missing ones."""
    position = {int(fap): index for index, fap in enumerate(available)}
    missing = [int(fap) for fap in wanted if int(fap) not in position]
    if missing:
        raise ClusterError(f"FAPs {missing} are not in the prepared data, which has {list(map(int, available))}")
    return np.array([position[int(fap)] for fap in wanted], dtype=np.int64)


def subsample_rows(frames: np.ndarray, count: int, *, seed: int) -> np.ndarray:
    """`count` rows of (N, F) drawn uniformly without replacement (all rows, in order, when N <= count)."""
    if len(frames) <= count:
        return frames
    chosen = np.sort(np.random.default_rng(seed).choice(len(frames), size=count, replace=False))
    return frames[chosen]


@dataclass(frozen=True)
class SweepRun:
    min_samples_per_class: int
    split_parameter: float
    merge_parameter: float
    classes: int
    error_square: float  # equation (1) on the clustered frames
    rms_frame_error_fap: float  # FAP units
    iterations: int
    converged: bool


def run_sweep(samples: np.ndarray, config: SweepConfig) -> tuple[list[SweepRun], dict[tuple, IsodataResult]]:
    """ISODATA on `samples` (N, F) for every (min size, P, C) of the grid; runs in grid order, and their results."""
    runs: list[SweepRun] = []
    results: dict[tuple, IsodataResult] = {}
    for min_samples in config.min_samples_rows:
        for split in config.split_parameters:
            for merge in config.merge_parameters:
                isodata_config = IsodataConfig(
                    expected_classes=config.expected_classes,
                    max_iterations=config.max_iterations,
                    min_samples_per_class=min_samples,
                    split_parameter=split,
                    merge_parameter=merge,
                    seed=config.seed,
                )
                result = isodata(samples, isodata_config)
                mapped = result.centres[result.labels]
                runs.append(
                    SweepRun(
                        min_samples_per_class=min_samples,
                        split_parameter=split,
                        merge_parameter=merge,
                        classes=len(result.centres),
                        error_square=error_square(samples, mapped),
                        rms_frame_error_fap=rms_frame_error(samples, mapped),
                        iterations=result.iterations,
                        converged=result.converged,
                    )
                )
                results[(min_samples, split, merge)] = result
    return runs, results


def table_rows(runs: Sequence[SweepRun], config: SweepConfig) -> list[dict]:
    """One Table 1 row per minimum class size: its best codable run (module docstring) and the grid's spread."""
    rows = []
    for min_samples in config.min_samples_rows:
        grid = [run for run in runs if run.min_samples_per_class == min_samples]
        codable = [run for run in grid if run.classes <= config.max_patterns]
        best = min(codable or grid, key=lambda run: (run.error_square, run.classes))
        rows.append(
            {
                "min_samples_per_class": min_samples,
                "split_parameter": best.split_parameter,
                "merge_parameter": best.merge_parameter,
                "classes": best.classes,
                "codable": best.classes <= config.max_patterns,
                "error_square": best.error_square,
                "rms_frame_error_fap": best.rms_frame_error_fap,
                "grid_classes_range": [min(run.classes for run in grid), max(run.classes for run in grid)],
                "grid_error_range": [min(run.error_square for run in grid), max(run.error_square for run in grid)],
            }
        )
    return rows


def choose_row(rows: Sequence[dict], config: SweepConfig) -> dict:
    """The codable row of lowest error (module docstring); ClusterError if no row fits the 5-bit code."""
    eligible = [row for row in rows if row["classes"] <= config.max_patterns]
    if not eligible:
        counts = [row["classes"] for row in rows]
        raise ClusterError(
            f"every Table 1 row has more than {config.max_patterns} classes ({counts}): "
            "raise the minimum class size or lower the expected number of classes"
        )
    return min(eligible, key=lambda row: (row["error_square"], row["classes"]))


def pattern_book(
    result: IsodataResult,
    fap_ids: Sequence[int],
    *,
    parameters: dict,
    data: dict,
    errors: dict,
) -> dict:
    """The pattern book as JSON-ready dict; centroids [patterns, FAPs] in FAP units, patterns by descending count."""
    order = np.argsort(-result.counts, kind="stable")
    return {
        "format": PATTERN_BOOK_FORMAT,
        "formatVersion": PATTERN_BOOK_VERSION,
        "units": "FAP",
        "faps": [int(fap) for fap in fap_ids],
        "centroids": [[round(float(v), 3) for v in row] for row in result.centres[order]],
        "counts": [int(c) for c in result.counts[order]],
        "parameters": parameters,
        "data": data,
        "errors": errors,
    }


def read_pattern_book(path: str | Path) -> dict:
    """A pattern book written by `cluster`, checked; returns the dict with `centroids` as (P, F) float64."""
    import json

    book = json.loads(Path(path).read_text(encoding="utf-8"))
    if book.get("format") != PATTERN_BOOK_FORMAT or book.get("formatVersion") != PATTERN_BOOK_VERSION:
        raise ClusterError(f"{path} is not a {PATTERN_BOOK_FORMAT} v{PATTERN_BOOK_VERSION} file: run `cluster` again")
    centroids = np.asarray(book["centroids"], dtype=np.float64)
    if centroids.ndim != 2 or centroids.shape[1] != len(book["faps"]) or len(centroids) == 0:
        raise ClusterError(f"{path}: centroids {centroids.shape} do not match {len(book['faps'])} FAPs")
    return {**book, "centroids": centroids}


def label_frames(faps: np.ndarray, valid: np.ndarray, centroids: np.ndarray) -> np.ndarray:
    """Nearest pattern of each frame (T,) int64; -1 where the frame is invalid. faps (T, F), centroids (P, F)."""
    labels = np.full(len(faps), -1, dtype=np.int64)
    if valid.any():
        labels[valid] = nearest_pattern(faps[valid], centroids)
    return labels


def sweep_config_json(config: SweepConfig) -> dict:
    return {key: list(value) if isinstance(value, tuple) else value for key, value in asdict(config).items()}
