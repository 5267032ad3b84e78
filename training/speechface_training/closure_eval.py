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
        from speechface_training.prediction_cache import predict

        times_s, fap_array, values = predict(self.sidecar_path, samples, sample_rate_hz)
        fap_ids = [int(fap) for fap in fap_array]
        opening = combined_track(values, fap_ids, _combination(fap_ids, MOUTH_OPENING))
        if opening is None:
            raise ClosureMetricError(f"{self.name} predicts neither FAPs 4 + 5 nor 51 + 52: no mouth opening")
        return Tracks(
            times_s,
            opening,
            combined_track(values, fap_ids, _combination(fap_ids, MOUTH_WIDTH)),
            combined_track(values, fap_ids, _combination(fap_ids, PROTRUSION)),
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


@dataclass
class VoiceValues:
    """What one predictor gave on one voice's utterances, before any metric: kept so that voices can be pooled."""

    utterances: int
    openings: list[MidpointValues]
    widths: list[MidpointValues]
    protrusions: list[MidpointValues]
    rests: list
    speech: list[np.ndarray]  # (K,) opening at speech frames, per utterance
    in_fap_units: bool

    @staticmethod
    def pooled(parts: Sequence[VoiceValues]) -> VoiceValues:
        if not parts:
            raise ClosureMetricError("no voices to pool")
        return VoiceValues(
            sum(part.utterances for part in parts),
            [v for part in parts for v in part.openings],
            [v for part in parts for v in part.widths],
            [v for part in parts for v in part.protrusions],
            [v for part in parts for v in part.rests],
            [v for part in parts for v in part.speech],
            all(part.in_fap_units for part in parts),
        )


def with_trailing_silence(
    samples: np.ndarray, sample_rate_hz: float, segments: Sequence[PhoneSegment], seconds: float
) -> tuple[np.ndarray, list[PhoneSegment]]:
    """Digital silence appended so that the last pause lasts at least `seconds` (as Festival's synthesis does):
    (N',) samples and the segments with the final SIL extended (or added). Unchanged when it is long enough."""
    from speechface_training.phones.timing import SILENCE

    segments = list(segments)
    duration_s = len(samples) / sample_rate_hz
    if segments and segments[-1].phone == SILENCE:
        last_speech_end_s = segments[-1].start_s
    else:
        last_speech_end_s = segments[-1].end_s if segments else duration_s
    missing_s = seconds - (duration_s - last_speech_end_s)
    if missing_s <= 0:
        return samples, segments
    padded = np.concatenate([samples, np.zeros(int(np.ceil(missing_s * sample_rate_hz)))])
    end_s = len(padded) / sample_rate_hz
    if segments and segments[-1].phone == SILENCE:
        segments[-1] = PhoneSegment(segments[-1].start_s, end_s, SILENCE)
    else:
        segments.append(PhoneSegment(last_speech_end_s, end_s, SILENCE))
    return padded, segments


def collect_voice(
    predictor, corpus: Sequence[tuple[Path, list[PhoneSegment]]], *, trailing_silence_s: float = 0.0
) -> VoiceValues:
    """Run `predictor` on each (audio file, phones) of one voice; `trailing_silence_s` > 0 pads each utterance's
    last pause to that length with digital silence (flite and espeak-ng end within ~0.15 s of the last phone)."""
    import soundfile

    values = VoiceValues(len(corpus), [], [], [], [], [], True)
    for wav_path, segments in corpus:
        samples, sample_rate_hz = soundfile.read(str(wav_path), dtype="float64", always_2d=False)
        if samples.ndim != 1:
            samples = samples.mean(axis=1)
        if trailing_silence_s > 0:
            samples, segments = with_trailing_silence(samples, float(sample_rate_hz), segments, trailing_silence_s)
        tracks = predictor.tracks(samples, float(sample_rate_hz))
        values.in_fap_units = tracks.in_fap_units
        values.openings.append(MidpointValues.of(tracks.times_s, tracks.opening, segments))
        if tracks.width is not None:
            values.widths.append(MidpointValues.of(tracks.times_s, tracks.width, segments))
        if tracks.protrusion is not None:
            values.protrusions.append(MidpointValues.of(tracks.times_s, tracks.protrusion, segments))
        values.rests.extend(pause_rests(tracks.times_s, tracks.opening, segments))
        values.speech.append(speech_values(tracks.times_s, tracks.opening, segments))
    return values


def voice_row(values: VoiceValues) -> dict[str, Any]:
    """Closure, rest, f/v, rounding and spread metrics of collected values (closure.py); None where undefined."""
    opening = MidpointValues.pooled(values.openings)
    widths, protrusions = values.widths, values.protrusions
    row: dict[str, Any] = {
        "sentences": values.utterances,
        "bilabials": int(opening.bilabials.size),
        "open_vowels": int(opening.open_vowels.size),
        "labiodentals": int(opening.labiodentals.size),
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
    if values.in_fap_units:
        residual = _metric(rest_residual, values.rests) if values.rests else None
        row["rest"] = residual.__dict__ if residual else None
        speech = np.concatenate(values.speech) if values.speech else np.zeros(0)
        spread = _metric(opening_spread, speech)
        row["spread"] = None if spread is None else {"mean_fap": spread.mean, "range_5_95_fap": spread.range_5_95}
    return row


def score_voice(
    predictor, corpus: Sequence[tuple[Path, list[PhoneSegment]]], *, trailing_silence_s: float = 0.0
) -> dict[str, Any]:
    """Closure, rest, f/v, rounding and spread metrics of one predictor on one voice's sentences."""
    return voice_row(collect_voice(predictor, corpus, trailing_silence_s=trailing_silence_s))


def spread_across_voices(rows: dict[str, dict[str, Any]]) -> dict[str, Any] | None:
    """Per-voice mean opening over the same sentences: the smallest and largest voice mean (FAP units), their
    ratio, and the same for the 5-95 % range; None without FAP-unit spreads (the energy envelope)."""
    spreads = {voice: row["spread"] for voice, row in rows.items() if row.get("spread")}
    if not spreads:
        return None
    means = {voice: spread["mean_fap"] for voice, spread in spreads.items()}
    ranges = {voice: spread["range_5_95_fap"] for voice, spread in spreads.items()}
    low, high = min(means, key=means.get), max(means, key=means.get)
    return {
        "voices": len(spreads),
        "mean_fap_min": means[low],
        "mean_fap_min_voice": low,
        "mean_fap_max": means[high],
        "mean_fap_max_voice": high,
        "mean_ratio_max_min": means[high] / means[low] if means[low] > 0 else None,
        "range_5_95_fap_min": min(ranges.values()),
        "range_5_95_fap_max": max(ranges.values()),
    }


@dataclass(frozen=True)
class VoiceCorpus:
    """One voice's (or speaker's) utterances: (audio file, phones) pairs, and the trailing pause to pad to."""

    items: Sequence[tuple[Path, list[PhoneSegment]]]
    trailing_silence_s: float = 0.0


def closure_table(
    predictors,
    voices: dict[str, Sequence[tuple[Path, list[PhoneSegment]]] | VoiceCorpus],
    *,
    pools: dict[str, Sequence[str]] | None = None,
    progress=True,
) -> dict[str, dict[str, Any]]:
    """{predictor name: {voice: row}} for every predictor and voice, and a row for each pool (a name for a list of
    voices whose phones are pooled before the metrics, e.g. every held-out LibriSpeech speaker)."""
    from speechface_training.progress import progress_bar

    corpora = {name: c if isinstance(c, VoiceCorpus) else VoiceCorpus(c) for name, c in voices.items()}
    for pool, members in (pools or {}).items():
        absent = [voice for voice in members if voice not in corpora]
        if absent or not members:
            raise ClosureMetricError(f"pool {pool!r} names voices that are not scored: {absent or 'none given'}")
    table: dict[str, dict[str, Any]] = {}
    jobs = [(predictor, voice) for predictor in predictors for voice in corpora]
    collected: dict[str, dict[str, VoiceValues]] = {}
    for predictor, voice in progress_bar(jobs, desc="closure-eval", unit="voice", enabled=progress):
        corpus = corpora[voice]
        values = collect_voice(predictor, corpus.items, trailing_silence_s=corpus.trailing_silence_s)
        collected.setdefault(predictor.name, {})[voice] = values
        table.setdefault(predictor.name, {})[voice] = voice_row(values)
    for name, by_voice in collected.items():
        for pool, members in (pools or {}).items():
            table[name][pool] = voice_row(VoiceValues.pooled([by_voice[voice] for voice in members]))
    return table


def _format(value: float | None, pattern: str) -> str:
    return "–" if value is None else pattern.format(value)


def format_closure_markdown(table: dict[str, dict[str, Any]], voices: Sequence[str] | None = None) -> str:
    """The closure/rest rows of `table`, of `voices` only when given (in the table's order)."""
    lines = [
        "| predictor | voice | closure AUC | closure depth | /f v/ AUC | rounding: width AUC "
        "| rounding: protrusion AUC | rest residual (% MNS0) | return to 2 % (s) | opening mean (FAP) "
        "| opening 5-95 % range (FAP) |",
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for name, rows in table.items():
        for voice, row in rows.items():
            if voices is not None and voice not in voices:
                continue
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
