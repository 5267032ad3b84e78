"""The evaluation report: Markdown tables (the paper's Table 2 and ours), JSON, and the paper's Fig. 6 plot."""

from __future__ import annotations

import json
import re
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from speechface_training.evaluate import ClipData, Predictor, truth_at

CLOSED_SPLIT = "train"
OPEN_SPLIT = "test"
UPPER_LIP = ((4, -1.0), (51, -1.0))  # upper-lip height = -FAP 4, or -FAP 51


def _number(value: float | None, digits: int = 3) -> str:
    return "n/a" if value is None else f"{value:.{digits}f}"


def _split_label(split: str, results: Sequence[dict]) -> str:
    clips = max((result["splits"].get(split, {}).get("clips", 0) for result in results), default=0)
    name = {CLOSED_SPLIT: "closed set", OPEN_SPLIT: "open set"}.get(split, "clips")
    return f"{name} (`{split}`, {clips} clips)"


def report_markdown(results: Sequence[dict], *, data: dict, eval_faps: Sequence[int], pattern_source: str) -> str:
    splits = [split for split in (CLOSED_SPLIT, OPEN_SPLIT) if any(split in r["splits"] for r in results)]
    splits += sorted({s for r in results for s in r["splits"]} - set(splits) - {"val"})
    lines = [
        f"# Evaluation on {data['name']}",
        "",
        f"Prepared data: `{data['prepared']}` ({data['clips']} clips scored). Every figure below comes from "
        "`python -m speechface_training evaluate`; definitions in `speechface_training/evaluate.py`. Each predictor "
        "is scored at its own output rate on valid frames only; baselines at the first model's rate.",
        "",
        f"## Table 2: equation (1), ||X - Y||_F / ||X||_F, on the FAPs {list(eval_faps)}",
        "",
        "| predictor | " + " | ".join(_split_label(split, results) for split in splits) + " |",
        "| --- | " + " | ".join("---" for _ in splits) + " |",
    ]
    for result in results:
        cells = [_number(result["splits"].get(split, {}).get("error_square"), 4) for split in splits]
        lines.append(f"| {result['name']} ({result['kind']}) | " + " | ".join(cells) + " |")
    lines += [
        "",
        "The paper's Table 2 (five sentences each, its own error scale): closed set 1.209910, open set 3.258232. "
        "0 is perfect; 1 is what the neutral face (all FAPs 0) scores.",
        "",
    ]
    for split in splits:
        lines += [
            f"## Details, {_split_label(split, results)}",
            "",
            "| predictor | rate (Hz) | eq. (1) | RMS frame error (FAP units) | eq. (1) on all its FAPs "
            "| mouth opening r (mean / median) | mouth width r (mean / median) | pattern accuracy "
            "| offset (ms, + = face lags) |",
            "| --- | --- | --- | --- | --- | --- | --- | --- | --- |",
        ]
        for result in results:
            metrics = result["splits"].get(split)
            if metrics is None:
                continue
            opening, width = metrics["mouth_opening_r"], metrics["mouth_width_r"]
            lines.append(
                f"| {result['name']} | {result['frame_rate_hz']:g} | {_number(metrics['error_square'], 4)} "
                f"| {_number(metrics['rms_frame_error_fap'], 1)} | {_number(metrics['error_square_own_faps'], 4)} "
                f"| {_number(opening['mean'])} / {_number(opening['median'])} "
                f"| {_number(width['mean'])} / {_number(width['median'])} "
                f"| {_number(metrics['pattern_accuracy'])} | {_number(metrics['offset_ms'], 0)} |"
            )
        lines.append("")
    split = OPEN_SPLIT if OPEN_SPLIT in splits else (splits[0] if splits else None)
    if split is not None:
        faps = sorted({int(fap) for r in results for fap in r["splits"].get(split, {}).get("rmse_per_fap", {})})
        lines += [
            f"## Per-FAP RMSE, {_split_label(split, results)}, FAP units",
            "",
            "| FAP | " + " | ".join(result["name"] for result in results) + " |",
            "| --- | " + " | ".join("---" for _ in results) + " |",
        ]
        for fap in faps:
            cells = [
                _number(result["splits"].get(split, {}).get("rmse_per_fap", {}).get(str(fap)), 1) for result in results
            ]
            lines.append(f"| {fap} | " + " | ".join(cells) + " |")
        lines.append("")
    lines += [f"Pattern book for pattern accuracy: {pattern_source}.", ""]
    return "\n".join(lines)


def write_report(
    out_dir: Path, results: Sequence[dict], *, data: dict, eval_faps: Sequence[int], pattern_source: str, stem: str
) -> list[Path]:
    out_dir.mkdir(parents=True, exist_ok=True)
    markdown_path, json_path = out_dir / f"{stem}.md", out_dir / f"{stem}.json"
    markdown_path.write_text(
        report_markdown(results, data=data, eval_faps=eval_faps, pattern_source=pattern_source), encoding="utf-8"
    )
    payload = {"data": data, "evalFaps": list(eval_faps), "patternBook": pattern_source, "predictors": list(results)}
    json_path.write_text(json.dumps(payload, indent=2) + "\n", encoding="utf-8")
    return [markdown_path, json_path]


def _upper_lip(values: np.ndarray, fap_ids: Sequence[int]) -> tuple[np.ndarray, int] | None:
    for fap, sign in UPPER_LIP:
        if fap in fap_ids:
            return sign * values[:, list(fap_ids).index(fap)], fap
    return None


def plot_fig6(path: Path, clips: Sequence[ClipData], predictors: Sequence[Predictor]) -> bool:
    """Upper-lip height, tracked and predicted, for one train and one test clip (the first of each by name).

    Returns False (and writes nothing) when no clip or no predictor has an upper-lip FAP.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    chosen = []
    for split in (CLOSED_SPLIT, OPEN_SPLIT):
        candidates = sorted((clip for clip in clips if clip.split == split), key=lambda clip: clip.name)
        if candidates:
            chosen.append(candidates[0])
    if not chosen:
        chosen = sorted(clips, key=lambda clip: clip.name)[:1]
    if not chosen or _upper_lip(np.zeros((1, len(chosen[0].fap_ids))), chosen[0].fap_ids) is None:
        return False
    figure, axes = plt.subplots(len(chosen), 1, figsize=(8.0, 2.8 * len(chosen)), squeeze=False)
    for axis, clip in zip(axes[:, 0], chosen, strict=True):
        tracked, fap = _upper_lip(np.nan_to_num(clip.faps), clip.fap_ids)
        tracked = np.where(clip.valid, tracked, np.nan)
        axis.plot(clip.frame_times_s, tracked, color="black", linewidth=2, label=f"tracked (video, {fap=})")
        for predictor in predictors:
            if fap not in predictor.fap_ids:
                continue
            prediction = predictor.predict(clip)
            predicted, _ = _upper_lip(prediction.values, prediction.fap_ids)
            _, valid = truth_at(clip, prediction.times_s, [fap])
            axis.plot(
                prediction.times_s,
                np.where(valid, predicted, np.nan),
                linewidth=1.2,
                label=f"{predictor.name} ({predictor.frame_rate_hz:g} Hz)",
            )
        kind = {CLOSED_SPLIT: "training clip (closed set)", OPEN_SPLIT: "test clip (open set)"}.get(
            str(clip.split), "clip"
        )
        axis.set_title(f"{kind}: {clip.name}", fontsize=9)
        axis.set_xlabel("time (s)")
        axis.set_ylabel(f"upper-lip height, -FAP {fap}\n(MNS/1024)")
        axis.legend(fontsize=7, loc="upper right")
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)
    return True


ENERGY_ENVELOPE = "energy envelope"  # closure_eval's row; on s1 its figures are the energy jaw baseline's
ENERGY_JAW = "energy jaw"


def _median(values: list[float]) -> float | None:
    return float(np.median(values)) if values else None


def issue9_rows(
    results: Sequence[dict],
    closure: dict[str, dict[str, dict]],
    *,
    synthetic_voices: Sequence[str],
    pools: dict[str, Sequence[str]],
    s1_split: str = OPEN_SPLIT,
) -> list[dict]:
    """The issue-9 table, one row per closure predictor (models, then the energy envelope), unseen data only.

    - s1: mouth-opening r and width r (means over clips) and eq. (1) of `s1_split`; the energy envelope row takes
      the energy jaw baseline's (the same RMS energy, fitted on s1 train to FAPs).
    - closure AUC and depth of each held-out synthetic voice and of each pool (e.g. the LibriSpeech test speakers).
    - rest residual and return time: median and worst (largest) over the synthetic voices.
    - /f v/ and rounding AUCs of the pool of all synthetic voices (phones pooled), when there is one.
    - spread: the per-voice mean opening over the same sentences, smallest and largest voice and their ratio.
    """
    from speechface_training.closure_eval import spread_across_voices

    by_name = {result["name"]: result for result in results}
    rows = []
    for name, voices in closure.items():
        s1 = by_name.get(ENERGY_JAW if name == ENERGY_ENVELOPE else name, {}).get("splits", {}).get(s1_split)
        rests = [voices[v]["rest"] for v in synthetic_voices if v in voices and voices[v].get("rest")]
        synthetic_pool = next((voices[p] for p, members in pools.items() if list(members) == list(synthetic_voices)
                               and p in voices), None)  # fmt: skip
        returns = [rest["median_return_s"] for rest in rests]
        rows.append(
            {
                "predictor": name,
                "s1": None
                if s1 is None
                else {
                    "split": s1_split,
                    "clips": s1["clips"],
                    "mouth_opening_r": s1["mouth_opening_r"]["mean"],
                    "mouth_opening_r_median": s1["mouth_opening_r"]["median"],
                    "mouth_width_r": s1["mouth_width_r"]["mean"],
                    "error_square": s1["error_square"],
                },
                "closure": {
                    voice: {
                        "auc": voices[voice]["closure_auc"],
                        "depth_percent": voices[voice]["closure_depth_percent"],
                        "bilabials": voices[voice]["bilabials"],
                    }
                    for voice in [*synthetic_voices, *pools]
                    if voice in voices
                },
                "rest_residual_percent_mns0": {
                    "median": _median([rest["residual_percent_mns0"] for rest in rests]),
                    "worst": max((rest["residual_percent_mns0"] for rest in rests), default=None),
                },
                "return_s": {
                    "median": _median([value for value in returns if value is not None]),
                    "worst": None if not returns or None in returns else max(returns),
                    "never_returned_voices": sum(value is None for value in returns),
                },
                "labiodental_auc": None if synthetic_pool is None else synthetic_pool["labiodental_auc"],
                "rounding_width_auc": None if synthetic_pool is None else synthetic_pool["rounding_width_auc"],
                "rounding_protrusion_auc": None
                if synthetic_pool is None
                else synthetic_pool["rounding_protrusion_auc"],
                "spread": spread_across_voices({v: voices[v] for v in synthetic_voices if v in voices}),
                "spread_by_pool": {  # other pools' members speak different sentences: a looser comparison
                    pool: spread_across_voices({v: voices[v] for v in members if v in voices})
                    for pool, members in pools.items()
                    if list(members) != list(synthetic_voices)
                },
            }
        )
    return rows


def issue9_markdown(rows: Sequence[dict], *, synthetic_voices: Sequence[str], pools: Sequence[str]) -> str:
    """Two Markdown tables of `issue9_rows`: s1 and the synthetic-voice aggregates, then closure per voice."""
    lines = [
        "| predictor | s1 test mouth-opening r (mean / median) | s1 test mouth-width r | s1 test eq. (1) "
        "| rest residual, % MNS0 (median / worst voice) | return to 2 % (s, median / worst) | /f v/ AUC "
        "| rounding: width / protrusion AUC | opening mean per voice, FAP (smallest – largest, ratio) |",
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for row in rows:
        s1, rest, back, spread = row["s1"] or {}, row["rest_residual_percent_mns0"], row["return_s"], row["spread"]
        worst_return = "never" if back["never_returned_voices"] else _number(back["worst"], 2)
        rest_text = "–" if rest["median"] is None else f"{rest['median']:.1f} / {rest['worst']:.1f}"
        return_text = (
            "–"
            if not (back["median"] is not None or back["never_returned_voices"])
            else (f"{_number(back['median'], 2)} / {worst_return}")
        )
        width_text = f"{_number(row['rounding_width_auc'])} / {_number(row['rounding_protrusion_auc'])}"
        if row["rounding_width_auc"] is None and row["rounding_protrusion_auc"] is None:
            width_text = "–"
        spread_text = "–"
        if spread:
            ratio = _number(spread["mean_ratio_max_min"], 2)
            spread_text = f"{spread['mean_fap_min']:.0f} – {spread['mean_fap_max']:.0f} ({ratio})"
        opening = f"{_number(s1.get('mouth_opening_r'))} / {_number(s1.get('mouth_opening_r_median'))}"
        lines.append(
            f"| {row['predictor']} | {opening} "
            f"| {_number(s1.get('mouth_width_r'))} | {_number(s1.get('error_square'))} "
            f"| {rest_text} | {return_text} | {_number(row['labiodental_auc'])} | {width_text} | {spread_text} |"
        )
    for row in rows:
        for pool, spread in (row.get("spread_by_pool") or {}).items():
            if spread:
                lines.append(
                    f"\n{row['predictor']}, {pool} ({spread['voices']}, each its own sentences): mean opening per "
                    f"speaker {spread['mean_fap_min']:.0f} – {spread['mean_fap_max']:.0f} FAP units "
                    f"({_number(spread['mean_ratio_max_min'], 2)}), 5-95 % range {spread['range_5_95_fap_min']:.0f} – "
                    f"{spread['range_5_95_fap_max']:.0f}."
                )
    columns = [*synthetic_voices, *pools]
    lines += [
        "",
        "Closure AUC (open vowels above /p b m/; goal ≥ 0.97 playback, ≥ 0.95 live) / closure depth (median "
        "/p b m/ opening as % of the open-vowel median; goal ≤ 15 %), per held-out voice and pool:",
        "",
        "| predictor | " + " | ".join(columns) + " |",
        "| --- | " + " | ".join("---" for _ in columns) + " |",
    ]
    for row in rows:
        cells = []
        for voice in columns:
            cell = row["closure"].get(voice)
            if cell is None or cell["auc"] is None:
                cells.append("–")
            else:
                depth = "–" if cell["depth_percent"] is None else f"{cell['depth_percent']:.0f} %"
                cells.append(f"{cell['auc']:.3f} / {depth}")
        lines.append(f"| {row['predictor']} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def unseen_markdown(unseen: dict) -> str:
    """The report's issue-9 section from evaluate's `data.unseen` (description, voices, pools, closure, issue9)."""
    from speechface_training.closure_eval import format_closure_markdown

    voices, pools = unseen["voices"], unseen["pools"]
    return (
        "\n## Issue 9 table: unseen data only (unseen.py, closure.py)\n\n"
        + "".join(f"- {line}\n" for line in unseen["description"])
        + "\n"
        + issue9_markdown(unseen["issue9"], synthetic_voices=voices, pools=pools)
        + "\nGoals of issue 9, on the figures above:\n\n"
        + "".join(f"{line}\n" for line in issue9_goals(unseen["issue9"]))
        + "\n### Closure and rest per held-out voice and pool\n\n"
        + format_closure_markdown(unseen["closure"], [*voices, *pools])
    )


GOALS = {  # issue 9: closure AUC per source's model; the others apply to both
    "closure_auc": {"live": 0.95, "playback": 0.97},
    "s1_mouth_opening_r": 0.92,
    "closure_depth_percent": 15.0,
    "rest_residual_percent_mns0": 2.0,
    "return_s": 0.150,
}


def issue9_goals(rows: Sequence[dict]) -> list[str]:
    """One line per row whose name has the word live or playback: each issue-9 goal, met or the distance left."""
    lines = []
    for row in rows:
        words = re.split(r"[-_ .]", row["predictor"])  # live, ship-live, playback-trunk-e20, ...
        kind = next((k for k in GOALS["closure_auc"] if k in words), None)
        if kind is None:
            continue
        parts = []
        r = (row["s1"] or {}).get("mouth_opening_r")
        if r is not None:
            goal = GOALS["s1_mouth_opening_r"]
            parts.append(f"s1 opening r {r:.3f} (≥ {goal}: " + ("met" if r >= goal else f"{goal - r:.3f} short") + ")")
        cells = {v: c for v, c in row["closure"].items() if c["auc"] is not None}
        if cells:
            goal = GOALS["closure_auc"][kind]
            met = [v for v, c in cells.items() if c["auc"] >= goal]
            low = min(cells, key=lambda v: cells[v]["auc"])
            parts.append(
                f"closure AUC ≥ {goal} on {len(met)} of {len(cells)} voices/pools "
                f"(lowest {cells[low]['auc']:.3f}, {low})"
            )
            depths = {v: c["depth_percent"] for v, c in cells.items() if c["depth_percent"] is not None}
            if depths:
                goal = GOALS["closure_depth_percent"]
                deep = [v for v, d in depths.items() if d <= goal]
                high = max(depths, key=depths.get)
                parts.append(
                    f"depth ≤ {goal:.0f} % on {len(deep)} of {len(depths)} (largest {depths[high]:.0f} %, {high})"
                )
        worst = row["rest_residual_percent_mns0"]["worst"]
        if worst is not None:
            goal = GOALS["rest_residual_percent_mns0"]
            parts.append(
                f"rest residual worst {worst:.1f} % MNS0 (≤ {goal:.0f} %: "
                + ("met" if worst <= goal else "missed")
                + ")"
            )
        back = row["return_s"]
        if back["median"] is not None or back["never_returned_voices"]:
            goal = GOALS["return_s"]
            worst_back = back["worst"]
            met = worst_back is not None and worst_back <= goal
            text = "never on some voice" if worst_back is None else f"worst {worst_back:.2f} s"
            parts.append(f"return to 2 % {text} (≤ {goal:.2f} s: " + ("met" if met else "missed") + ")")
        lines.append(f"- {row['predictor']}: " + "; ".join(parts) + ".")
    return lines
