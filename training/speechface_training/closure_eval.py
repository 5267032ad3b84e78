"""The closure/rest table: models and the energy envelope on synthetic voices with exact phone timings.

Each predictor turns a sentence's audio into tracks at its own frame times: a model through the Python reference
runtime (`runtime.predict_faps`; mouth opening −(FAP 4 + 5), width 53 + 54, protrusion 16 + 17, as `evaluate`
defines them), the energy envelope as the RMS of a 40 ms window centred on each 25 Hz frame (baselines.py's
energy, square-rooted so that silence is 0: rank metrics and the closure depth are scale-free, the rest residual
and spread in MNS0 are not defined for it). Metrics (closure.py) are pooled over the sentences of each voice.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from speechface_training.closure import (
    ClosureMetricError,
    MidpointValues,
    closure_auc,
    closure_depth_percent,
    labiodental_auc,
    opening_spread,
    pause_rests,
    rest_residual,
    rounding_protrusion_auc,
    rounding_width_auc,
    speech_values,
)
from speechface_training.phones.timing import PhoneSegment

ENERGY_FRAME_RATE_HZ = 25.0  # the energy envelope's frame rate (the default model's)
PROTRUSION = (((16, 17), 1.0),)


@dataclass(frozen=True)
class Tracks:
    times_s: np.ndarray  # (N,) seconds
    opening: np.ndarray  # (N,) FAP units (models) or RMS amplitude (energy envelope)
    width: np.ndarray | None  # (N,) FAP units, None when the predictor has no width
    protrusion: np.ndarray | None  # (N,) FAP units
    in_fap_units: bool  # False for the energy envelope


class ModelTracks:
    def __init__(self, sidecar_path: Path) -> None:
        import json

        from speechface_training.runtime import RuntimeInputError

        if not sidecar_path.is_file():
            raise RuntimeInputError("MODEL_NOT_FOUND", f"no sidecar at {sidecar_path}: pass the NAME.json of a model")
        self.sidecar_path = sidecar_path
        self.name = str(json.loads(sidecar_path.read_text(encoding="utf-8")).get("name") or sidecar_path.stem)

    def tracks(self, samples: np.ndarray, sample_rate_hz: float) -> Tracks:
        from speechface_training.evaluate import MOUTH_OPENING, MOUTH_WIDTH, _combination, combined_track
        from speechface_training.runtime import predict_faps

        track = predict_faps(self.sidecar_path, samples, sample_rate_hz)
        fap_ids = [int(fap) for fap in track.fap_ids]
        opening = combined_track(track.values, fap_ids, _combination(fap_ids, MOUTH_OPENING))
        if opening is None:
            raise ClosureMetricError(f"{self.name} predicts neither FAPs 4 + 5 nor 51 + 52: no mouth opening")
        return Tracks(
            track.times_s,
            opening,
            combined_track(track.values, fap_ids, _combination(fap_ids, MOUTH_WIDTH)),
            combined_track(track.values, fap_ids, _combination(fap_ids, PROTRUSION)),
            in_fap_units=True,
        )


class EnergyEnvelopeTracks:
    name = "energy envelope"

    def tracks(self, samples: np.ndarray, sample_rate_hz: float) -> Tracks:
        from speechface_training.baselines import frame_log_energy
        from speechface_training.evaluate import output_times

        times_s = output_times(len(samples) / sample_rate_hz, ENERGY_FRAME_RATE_HZ)
        rms = np.sqrt(10.0 ** frame_log_energy(samples, sample_rate_hz, times_s))
        return Tracks(times_s, rms, None, None, in_fap_units=False)


def _metric(function, values) -> float | None:
    try:
        return function(values)
    except ClosureMetricError:
        return None


def score_voice(predictor, corpus: Sequence[tuple[Path, list[PhoneSegment]]]) -> dict[str, Any]:
    """Closure, rest, f/v, rounding and spread metrics of one predictor on one voice's sentences."""
    import soundfile

    openings, widths, protrusions, rests, speech = [], [], [], [], []
    in_fap_units = True
    for wav_path, segments in corpus:
        samples, sample_rate_hz = soundfile.read(str(wav_path), dtype="float64", always_2d=False)
        tracks = predictor.tracks(samples, float(sample_rate_hz))
        in_fap_units = tracks.in_fap_units
        openings.append(MidpointValues.of(tracks.times_s, tracks.opening, segments))
        if tracks.width is not None:
            widths.append(MidpointValues.of(tracks.times_s, tracks.width, segments))
        if tracks.protrusion is not None:
            protrusions.append(MidpointValues.of(tracks.times_s, tracks.protrusion, segments))
        rests.extend(pause_rests(tracks.times_s, tracks.opening, segments))
        speech.append(speech_values(tracks.times_s, tracks.opening, segments))
    opening = MidpointValues.pooled(openings)
    row: dict[str, Any] = {
        "sentences": len(corpus),
        "bilabials": int(opening.bilabials.size),
        "open_vowels": int(opening.open_vowels.size),
        "closure_auc": _metric(closure_auc, opening),
        "closure_depth_percent": _metric(closure_depth_percent, opening),
        "labiodental_auc": _metric(labiodental_auc, opening),
        "rounding_width_auc": _metric(rounding_width_auc, MidpointValues.pooled(widths)) if widths else None,
        "rounding_protrusion_auc": (
            _metric(rounding_protrusion_auc, MidpointValues.pooled(protrusions)) if protrusions else None
        ),
        "rest": None,
        "spread": None,
    }
    if in_fap_units:
        residual = rest_residual(rests) if rests else None
        row["rest"] = residual.__dict__ if residual else None
        spread = opening_spread(np.concatenate(speech))
        row["spread"] = {"mean_fap": spread.mean, "range_5_95_fap": spread.range_5_95}
    return row


def closure_table(predictors, voices: dict[str, Sequence[tuple[Path, list[PhoneSegment]]]], *, progress=True):
    """{predictor name: {voice: row}} for every predictor and voice."""
    from speechface_training.progress import progress_bar

    table: dict[str, dict[str, Any]] = {}
    jobs = [(predictor, voice) for predictor in predictors for voice in voices]
    for predictor, voice in progress_bar(jobs, desc="closure-eval", unit="voice", enabled=progress):
        table.setdefault(predictor.name, {})[voice] = score_voice(predictor, voices[voice])
    return table


def _format(value: float | None, pattern: str) -> str:
    return "–" if value is None else pattern.format(value)


def format_closure_markdown(table: dict[str, dict[str, Any]]) -> str:
    lines = [
        "| predictor | voice | closure AUC | closure depth | /f v/ AUC | rounding: width AUC "
        "| rounding: protrusion AUC | rest residual (% MNS0) | return to 2 % (s) | opening mean (FAP) "
        "| opening 5-95 % range (FAP) |",
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for name, voices in table.items():
        for voice, row in voices.items():
            rest = row["rest"] or {}
            spread = row["spread"] or {}
            returned = rest.get("median_return_s")
            return_text = "–" if not rest else ("never" if returned is None else f"{returned:.2f}")
            lines.append(
                f"| {name} | {voice} | {_format(row['closure_auc'], '{:.3f}')} "
                f"| {_format(row['closure_depth_percent'], '{:.0f} %')} | {_format(row['labiodental_auc'], '{:.3f}')} "
                f"| {_format(row['rounding_width_auc'], '{:.3f}')} "
                f"| {_format(row['rounding_protrusion_auc'], '{:.3f}')} "
                f"| {_format(rest.get('residual_percent_mns0'), '{:.1f}')} | {return_text} "
                f"| {_format(spread.get('mean_fap'), '{:.0f}')} | {_format(spread.get('range_5_95_fap'), '{:.0f}')} |"
            )
    return "\n".join(lines) + "\n"


def write_closure_report(table: dict[str, dict[str, Any]], out_dir: Path, *, stem: str, title: str) -> Path:
    from speechface_training.atomic import write_json_atomic, write_text_atomic

    write_json_atomic(out_dir / f"{stem}.json", table, allow_nan=False)
    markdown = f"# {title}\n\n" + format_closure_markdown(table)
    write_text_atomic(out_dir / f"{stem}.md", markdown)
    return out_dir / f"{stem}.md"
