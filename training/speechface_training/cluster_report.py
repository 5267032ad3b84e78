"""The Table 1 report of a clustering sweep: Markdown, JSON and a plot of error against class count."""

from __future__ import annotations

import json
from collections.abc import Sequence
from dataclasses import asdict
from pathlib import Path

from speechface_training.cluster import SweepConfig, SweepRun, sweep_config_json


def sweep_markdown(rows: Sequence[dict], chosen: dict, *, config: SweepConfig, data: dict) -> str:
    """Table 1 as Markdown, with how it was made and which row was chosen."""
    lines = [
        f"# Face patterns: the paper's Table 1 on {data['name']}",
        "",
        f"ISODATA (`speechface_training.isodata`) on {data['frames_clustered']} of the {data['frames_available']} "
        f"valid frames of {data['clips']} `{data['split']}` clips ({data['faps_count']} FAPs, FAP units); "
        f"expected classes {config.expected_classes}, at most {config.max_iterations} iterations, seed {config.seed}. "
        f"Each row is the lowest-error run of a grid P in {list(config.split_parameters)} x "
        f"C in {list(config.merge_parameters)} with at most {config.max_patterns} classes (what 5 output bits code); "
        "the grid's spread is shown too. Error: equation (1) read as "
        "||X - Y||_F / ||X||_F (see `metrics.py`): 0 is perfect, 1 is the neutral face.",
        "",
        "| row | min samples per class | P / C (best) | classes | error square, eq. (1) | RMS frame error (FAP units) "
        "| classes over the grid | error over the grid |",
        "| --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for number, row in enumerate(rows, start=1):
        marker = " **(chosen)**" if row is chosen else ("" if row["codable"] else " (over 32: not codable)")
        lines.append(
            f"| {number} | {row['min_samples_per_class']} | P={row['split_parameter']}, C={row['merge_parameter']} "
            f"| {row['classes']}{marker} | {row['error_square']:.4f} | {row['rms_frame_error_fap']:.1f} "
            f"| {row['grid_classes_range'][0]}-{row['grid_classes_range'][1]} "
            f"| {row['grid_error_range'][0]:.4f}-{row['grid_error_range'][1]:.4f} |"
        )
    lines += [
        "",
        f"Chosen: {chosen['classes']} patterns (min samples {chosen['min_samples_per_class']}, "
        f"P={chosen['split_parameter']}, C={chosen['merge_parameter']}): the row of lowest error among rows with at "
        f"most {config.max_patterns} classes (5 output bits), the rule that gives the paper's own choice (29) on its "
        "Table 1, where it saw the error curve flatten.",
        "",
        "The paper's Table 1 for comparison (6,200 frames of its own marker data, its own error scale): 32 -> 18 "
        "classes, 3.56; 20 -> 21, 4.81; 10 -> 23, 2.95; 5 -> 29, 2.92; 3 -> 33, 3.00.",
        "",
    ]
    return "\n".join(lines)


def write_sweep_report(
    out_dir: Path,
    *,
    runs: Sequence[SweepRun],
    rows: Sequence[dict],
    chosen: dict,
    config: SweepConfig,
    data: dict,
    stem: str = "table1",
) -> list[Path]:
    """Write STEM.md, STEM.json and STEM.png into `out_dir`; returns the paths."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out_dir.mkdir(parents=True, exist_ok=True)
    markdown_path = out_dir / f"{stem}.md"
    json_path = out_dir / f"{stem}.json"
    plot_path = out_dir / f"{stem}.png"
    markdown_path.write_text(sweep_markdown(rows, chosen, config=config, data=data), encoding="utf-8")
    payload = {
        "config": sweep_config_json(config),
        "data": data,
        "rows": list(rows),
        "chosen": chosen,
        "runs": [asdict(run) for run in runs],
    }
    json_path.write_text(json.dumps(payload, indent=2) + "\n", encoding="utf-8")

    figure, axis = plt.subplots(figsize=(6.4, 4.0))
    axis.scatter(
        [run.classes for run in runs],
        [run.error_square for run in runs],
        s=12,
        color="0.6",
        label="every run of the P x C grid",
    )
    ordered = sorted(rows, key=lambda row: row["classes"])
    axis.plot(
        [row["classes"] for row in ordered],
        [row["error_square"] for row in ordered],
        marker="o",
        color="tab:blue",
        label="Table 1 rows (best codable run per min class size)",
    )
    for row in rows:
        axis.annotate(
            f"min {row['min_samples_per_class']}",
            (row["classes"], row["error_square"]),
            textcoords="offset points",
            xytext=(4, 4),
            fontsize=7,
        )
    axis.axvline(chosen["classes"], color="tab:red", linestyle="--", label=f"chosen: {chosen['classes']} patterns")
    axis.set_xlabel("classes")
    axis.set_ylabel("error square, eq. (1) (||X-Y||_F / ||X||_F)")
    axis.set_title(f"ISODATA sweep on {data['name']} ({data['frames_clustered']} frames)")
    axis.legend(fontsize=7)
    figure.tight_layout()
    figure.savefig(plot_path, dpi=110)
    plt.close(figure)
    return [markdown_path, json_path, plot_path]
