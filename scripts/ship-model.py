"""Ships an exported model under a shipped name: copies NAME.json, its .onnx, .sequence.onnx and .streaming.onnx
(written by `python -m speechface_training export`) into a models folder as SHIPPED.{json,onnx,sequence.onnx,
streaming.onnx}, with the sidecar's `name`, `modelFile`, `sequence.modelFile` and `streaming.modelFile` renamed,
refuses files over 1 MB, and writes the model card SHIPPED.md (export.write_model_card) with the given known limits
and, from an evaluation summary, a table on unseen data.

Usage: training/.venv/bin/python scripts/ship-model.py training/work/models/ship-live.json --name live \
           --out public/models [--summary /work/notes/t9-eval-done.json] [--limits-of live]
"""

from __future__ import annotations

import argparse
import json
import shutil
from pathlib import Path
from typing import Any

from speechface_training.atomic import write_text_atomic
from speechface_training.export import write_model_card
from speechface_training.sidecar import read_sidecar, sidecar_json_text

MAX_BYTES = 1_000_000  # issue 9: each shipped model ≤ 1 MB (its .onnx, and its sequence and streaming models)
NETWORKS = ("sequence", "streaming")  # the sidecar's optional networks besides the batch model, NAME.KIND.onnx

COMMON_LIMITS = [
    "The face side is learned from one speaker's video (GRID s1, male, British English, read GRID-grammar "
    "sentences): other voices drive it through the phonetic trunk trained on every labelled voice (GRID s1 and the "
    "train voices of phones/voice_split.py), but the faces it makes are s1's.",
    "Predicts the average face for a sound: brows, blinks and head motion (FAPs 19-22, 31-36, 48-50) are barely "
    "predictable from audio and stay close to the speaker's mean; lips and jaw carry the signal.",
    "Targets come from a face tracker (MediaPipe face mesh), not markers: tracker noise and its smoothing bound "
    "what the model can learn, most for lip protrusion and eyelids.",
    "Trained with class templates (training/speechface_training/phonetic_train.py, `--template-weight`): frames of "
    "voices without video are pulled toward s1's mean face for their phone class. That is what makes the lips close "
    "and open on other voices; it costs some of s1's own variation: on s1's test clips the mouth-opening r is below "
    "`default`'s (the table above).",
]
LIMITS = {
    "live": [
        "For live sources (microphone, MediaStream, media element): it looks ahead only its `lookaheadSeconds`, so "
        "it decides a closure or an opening from little of what follows.",
        *COMMON_LIMITS,
    ],
    "playback": [
        "For sound the runtime has before it plays it (bufferSource, pushSource/TTS, the CLI): its look-ahead is "
        "too long for a live microphone; the runtime gives live sources the `live` model.",
        *COMMON_LIMITS,
    ],
}


def shipped_sidecar(sidecar: dict[str, Any], name: str) -> dict[str, Any]:
    """The sidecar under the shipped name: `name`, `modelFile` and each network's `modelFile` renamed, nothing else."""
    renamed = {**sidecar, "name": name, "modelFile": f"{name}.onnx"}
    for kind in NETWORKS:
        if kind in sidecar:
            renamed[kind] = {**sidecar[kind], "modelFile": f"{name}.{kind}.onnx"}
    return renamed


def _cell(value: Any) -> str:
    if value is None:
        return "–"
    if isinstance(value, float):
        return f"{value:.3f}"
    return str(value)


def unseen_table(summary: dict[str, Any]) -> list[str]:
    """Markdown lines of the summary's headline table: its "headline_markdown" as written (t9-eval-done.json),
    {"table": {"columns": [...], "rows": [{name, values}]}}, or {"figures": {model: {metric: value}}}
    (t9-ready.json's form); [] when it has none of them."""
    if isinstance(summary.get("headline_markdown"), str):
        return summary["headline_markdown"].rstrip("\n").split("\n")
    table = summary.get("table")
    if isinstance(table, dict) and "columns" in table and "rows" in table:
        columns = list(table["columns"])
        lines = ["| predictor | " + " | ".join(columns) + " |", "| --- |" + " --- |" * len(columns)]
        for row in table["rows"]:
            values = row.get("values", {})
            cells = [_cell(values.get(c)) for c in columns] if isinstance(values, dict) else map(_cell, values)
            lines.append(f"| {row['name']} | " + " | ".join(cells) + " |")
        return lines
    figures = summary.get("figures")
    if isinstance(figures, dict) and figures:
        columns = sorted({key for values in figures.values() if isinstance(values, dict) for key in values})
        lines = ["| predictor | " + " | ".join(columns) + " |", "| --- |" + " --- |" * len(columns)]
        for name, values in figures.items():
            lines.append(f"| {name} | " + " | ".join(_cell(values.get(c)) for c in columns) + " |")
        return lines
    return []


def _renamed(line: str, renames: dict[str, str]) -> str:
    for old, new in renames.items():
        line = line.replace(old, new)
    return line


def ship(
    source_json: Path,
    name: str,
    out: Path,
    *,
    summary: dict[str, Any] | None,
    limits: list[str],
    renames: dict[str, str] | None = None,
) -> Path:
    """Copies the model into `out` as NAME.*, writes its card (the summary's table with `renames` applied, e.g.
    the exported stems to the shipped names); returns the card's path."""
    renames = renames or {}
    sidecar = read_sidecar(source_json).json
    files = {source_json.parent / sidecar["modelFile"]: out / f"{name}.onnx"}
    for kind in NETWORKS:
        if kind in sidecar:
            files[source_json.parent / sidecar[kind]["modelFile"]] = out / f"{name}.{kind}.onnx"
    for source in files:
        if source.stat().st_size > MAX_BYTES:
            raise SystemExit(
                f"ship-model: {source} is {source.stat().st_size} bytes, over the 1 MB a shipped model may take"
            )
    out.mkdir(parents=True, exist_ok=True)
    for source, target in files.items():
        shutil.copyfile(source, target)
    json_path = out / f"{name}.json"
    write_text_atomic(json_path, sidecar_json_text(shipped_sidecar(dict(sidecar), name)))
    card = write_model_card(json_path, limits=limits)
    table = [_renamed(line, renames) for line in unseen_table(summary or {})]
    if table:
        text = card.read_text(encoding="utf-8")
        where = summary.get("source", "the issue-9 evaluation") if summary else ""
        section = [
            "## On unseen data (issue 9)",
            "",
            f"From {where}: speakers and voices that no training or tuning step saw (phones/voice_split.py). "
            f"`{name}` here is the model exported as `{Path(source_json).stem}`.",
            "",
            *table,
            "",
        ]
        marker = "## Known limits"
        text = text.replace(marker, "\n".join(section) + "\n" + marker, 1)
        write_text_atomic(card, text)
    return card


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("sidecar", type=Path, help="the exported NAME.json")
    parser.add_argument("--name", required=True, choices=sorted(LIMITS), help="the shipped name")
    parser.add_argument("--out", type=Path, default=Path("public/models"))
    parser.add_argument("--summary", type=Path, help="a JSON with the headline table (t9-eval-done.json)")
    parser.add_argument("--rename", action="append", default=[], metavar="OLD=NEW",
                        help="a predictor's name in the summary's table and the name to show (repeatable)")  # fmt: skip
    args = parser.parse_args()
    summary = json.loads(args.summary.read_text(encoding="utf-8")) if args.summary else None
    if summary is not None:
        summary.setdefault("source", f"`{args.summary.name}`")
    renames = dict(pair.split("=", 1) for pair in args.rename)
    card = ship(args.sidecar, args.name, args.out, summary=summary, limits=LIMITS[args.name], renames=renames)
    print(f"shipped {args.sidecar} as {args.out / args.name}.{{json,onnx}}; card {card}")


if __name__ == "__main__":
    main()
