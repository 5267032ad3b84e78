"""The summary figure written at the end of `train` and `evaluate`, beside their report (PNG, matplotlib Agg).

- `train`: OUT/summary.png from run.json's dict: the training and validation loss per epoch (log scale when
  positive), the best validation epoch marked; the validation RMSE per FAP beside the mean face's.
- `evaluate`: OUT/STEM-summary.png from STEM.json: per-FAP RMSE of every predictor on the last scored split (the
  open set when there is one), mouth-opening and mouth-width Pearson r per predictor and split, and the closure AUC
  per predictor and voice when the evaluation has a closure table (`--closure-voices`). The report has r for the
  mouth-opening and mouth-width combinations, not per FAP, so those are the r shown.

Every figure is FIGURE_SIZE_IN × DPI pixels, so its size is known without opening it.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

# Figure size in inches (width, height) and resolution: 1000 × 400 px for train, 1200 × 450 for evaluate.
TRAIN_FIGURE_SIZE_IN = (10.0, 4.0)
EVALUATION_FIGURE_SIZE_IN = (12.0, 4.5)
DPI = 100


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")  # files only: no display, the same on every machine
    import matplotlib.pyplot as plt

    return plt


def write_train_summary(run: dict[str, Any], out_dir: Path) -> Path:
    """OUT/summary.png from a finished run (train's return value, run.json's content); returns its path."""
    plt = _pyplot()
    from matplotlib.ticker import MaxNLocator

    history = run.get("history") or []
    figure, (axis, rmse_axis) = plt.subplots(1, 2, figsize=TRAIN_FIGURE_SIZE_IN, dpi=DPI)
    epochs = [entry["epoch"] for entry in history]
    for key, label in (("train_loss", "train"), ("val_loss", "validation")):
        axis.plot(epochs, [entry[key] for entry in history], marker="o" if len(epochs) < 20 else None, label=label)
    if history:
        best = min(history, key=lambda entry: entry["val_loss"])
        axis.axvline(best["epoch"], color="grey", linestyle=":", label=f"best validation (epoch {best['epoch']})")
        if all(entry["train_loss"] > 0 and entry["val_loss"] > 0 for entry in history):
            axis.set_yscale("log")
    axis.set_xlabel("epoch")
    axis.xaxis.set_major_locator(MaxNLocator(integer=True))
    axis.set_ylabel("loss (squared error per output)")
    axis.set_title(f"train {run.get('preset', '')}: {len(history)} epochs", fontsize=9)
    axis.legend(fontsize=8)
    axis.grid(alpha=0.3)
    # Validation RMSE per FAP against the mean face's (what predicting nothing scores).
    metrics = run.get("metrics") or {}
    by_fap, mean_face = metrics.get("val_rmse_fap_by_fap") or {}, metrics.get("val_rmse_fap_mean_face_by_fap") or {}
    faps = list(by_fap)
    positions = range(len(faps))
    if faps:
        rmse_axis.bar([p - 0.2 for p in positions], [by_fap[f] for f in faps], 0.4, label="model")
        mean_values = [mean_face.get(f, float("nan")) for f in faps]
        rmse_axis.bar([p + 0.2 for p in positions], mean_values, 0.4, label="mean face")
        rmse_axis.set_xticks(list(positions), faps, fontsize=6, rotation=90)
        rmse_axis.legend(fontsize=8)
    else:  # a run whose metrics have no per-FAP RMSE (e.g. the phonetic designs)
        rmse_axis.text(0.5, 0.5, "no per-FAP validation RMSE in run.json", ha="center", va="center", fontsize=9)
        rmse_axis.set_xticks([])
        rmse_axis.set_yticks([])
    rmse_axis.set_xlabel("FAP")
    rmse_axis.set_ylabel("val. RMSE (FAP units; rotations 1e-5 rad)")
    overall = metrics.get("val_rmse_fap")
    title = "per-FAP validation RMSE" + (f": mean {overall:.1f}" if overall is not None else "")
    rmse_axis.set_title(title, fontsize=9)
    return _save(figure, out_dir / "summary.png")


def write_evaluation_summary(report_json: Path, out_path: Path) -> Path:
    """`out_path` (PNG) from an evaluation report (`evaluate`'s STEM.json); returns it."""
    plt = _pyplot()
    report = json.loads(report_json.read_text(encoding="utf-8"))
    predictors: list[dict[str, Any]] = report["predictors"]
    closure: dict[str, dict[str, dict]] | None = (report.get("data") or {}).get("closure")
    panels = 3 if closure else 2
    figure, axes = plt.subplots(1, panels, figsize=EVALUATION_FIGURE_SIZE_IN, dpi=DPI, squeeze=False)
    _rmse_panel(axes[0, 0], predictors, [int(fap) for fap in report.get("evalFaps", [])])
    _r_panel(axes[0, 1], predictors)
    if closure:
        _closure_panel(axes[0, 2], closure)
    name = (report.get("data") or {}).get("name", "")
    figure.suptitle(f"evaluation {name}".strip(), fontsize=10)
    return _save(figure, out_path)


def _rmse_panel(axis, predictors: Sequence[dict], faps: list[int]) -> None:
    splits = [split for predictor in predictors for split in predictor["splits"]]
    split = "test" if "test" in splits else (splits[-1] if splits else None)
    width = 0.8 / max(1, len(predictors))
    for k, predictor in enumerate(predictors):
        rmse = (predictor["splits"].get(split) or {}).get("rmse_per_fap") or {}
        values = [rmse.get(str(fap), float("nan")) for fap in faps]
        axis.bar([i + k * width for i in range(len(faps))], values, width=width, label=predictor["name"])
    axis.set_xticks([i + 0.4 - width / 2 for i in range(len(faps))], [str(fap) for fap in faps], fontsize=7)
    axis.set_xlabel("FAP")
    axis.set_ylabel("RMSE (FAP units)")
    axis.set_title(f"per-FAP RMSE, {split} split", fontsize=9)
    axis.legend(fontsize=7)


def _r_panel(axis, predictors: Sequence[dict]) -> None:
    labels, opening, width = [], [], []
    for predictor in predictors:
        for split, metrics in predictor["splits"].items():
            labels.append(f"{predictor['name']}\n{split}")
            opening.append((metrics.get("mouth_opening_r") or {}).get("mean"))
            width.append((metrics.get("mouth_width_r") or {}).get("mean"))
    positions = range(len(labels))
    nan = float("nan")
    axis.barh([p - 0.2 for p in positions], [nan if v is None else v for v in opening], 0.4, label="mouth opening")
    axis.barh([p + 0.2 for p in positions], [nan if v is None else v for v in width], 0.4, label="mouth width")
    axis.set_yticks(list(positions), labels, fontsize=6)
    axis.invert_yaxis()
    axis.set_xlim(-0.2, 1.0)
    axis.set_xlabel("Pearson r, mean over clips")
    axis.set_title("mouth opening / width r", fontsize=9)
    axis.legend(fontsize=7)


def _closure_panel(axis, closure: dict[str, dict[str, dict]]) -> None:
    names = list(closure)
    voices = sorted({voice for rows in closure.values() for voice in rows})
    width = 0.8 / max(1, len(voices))
    for k, voice in enumerate(voices):
        values = [(closure[name].get(voice) or {}).get("closure_auc") for name in names]
        axis.bar(
            [i + k * width for i in range(len(names))],
            [float("nan") if value is None else value for value in values],
            width=width,
            label=voice,
        )
    axis.axhline(0.5, color="grey", linestyle=":", label="chance")
    axis.set_xticks([i + 0.4 - width / 2 for i in range(len(names))], names, fontsize=7, rotation=20)
    axis.set_ylim(0, 1)
    axis.set_ylabel("closure AUC")
    axis.set_title("bilabial closure vs open vowels", fontsize=9)
    axis.legend(fontsize=7)


def _save(figure, path: Path) -> Path:
    import matplotlib.pyplot as plt

    path.parent.mkdir(parents=True, exist_ok=True)
    figure.tight_layout()  # within the figure: its size stays FIGURE_SIZE_IN
    figure.savefig(path, dpi=DPI)  # no bbox "tight": the pixel size stays FIGURE_SIZE_IN × DPI
    plt.close(figure)
    return path
