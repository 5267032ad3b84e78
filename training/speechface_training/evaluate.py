"""Score speech-to-FAP predictors against tracked faces: the paper's Table 2 and ours.

Definitions (the paper leaves them open; these are the ones every figure in the report uses):
- Closed set = the `train` clips, open set = the `test` clips of the prepared data (the paper: five sentences from
  its training data and five not).
- Each predictor is scored at its own output rate: for model n at t_n = n / frameRateHz; the tracked FAPs are
  linearly interpolated from the video frames (`frame_times_s`, on the audio clock) to t_n, and a frame counts
  only when both video frames around it are valid. Baselines use the rate of the first model given (the video
  rate without a model), so that they share its frames.
- Table 2: equation (1) (`metrics.error_square`) pooled over all scored frames of the split, on the evaluation
  FAPs: the FAPs every model predicts and the data tracks, so that rows compare alike, less the rotation FAPs in
  1e-5 rad (eyeballs 23-26, head 48-50): one FAP unit of head pitch is not one FAP unit of lip motion, and a few
  degrees of head motion (thousands of units) would outweigh every lip FAP. `--faps` chooses others. Rotations
  still get their per-FAP RMSE.
- Per-FAP RMSE, in FAP units, for each FAP a predictor outputs and the data tracks.
- Mouth opening = -(FAP 4 + FAP 5) (the inner lips' midpoints apart: 4 lowers the upper lip, 5 raises the lower
  one), or -(FAP 51 + FAP 52) with outer lips only; mouth width = FAP 53 + FAP 54 (outer corners stretched
  outward), or 6 + 7. Pearson r per clip; the report gives the mean and median over clips where r is defined.
- Pattern accuracy: the share of scored frames whose predicted FAPs and tracked FAPs have the same nearest
  pattern of the pattern book (Euclidean in FAP units, as `cluster` labels frames), over the book's FAPs that the
  predictor outputs (all of them for `paper`; `pattern_faps_used` says how many).
- Audio-video offset: the lag of the best pooled cross-correlation between predicted and tracked mouth opening
  over +/- 0.5 s, in ms; positive = the tracked face lags the (audio-driven) prediction.
- Upper-lip height for Fig. 6 = -FAP 4 (or -FAP 51), in FAP units (MNS/1024).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Protocol

import numpy as np

from speechface_training.baselines import EnergyJaw, MeanFace, frame_log_energy
from speechface_training.metrics import (
    best_lag,
    error_square,
    lagged_correlation,
    nearest_pattern,
    pearson_r,
    rms_frame_error,
    rmse_per_column,
)
from speechface_training.progress import progress_bar

OFFSET_SEARCH_S = 0.5  # the cross-correlation lag search spans +/- this many seconds


class EvaluationError(ValueError):
    """Inputs `evaluate` cannot score; the message names the problem and the fix."""


@dataclass(frozen=True)
class ClipData:
    """One clip's tracked FAPs and audio."""

    name: str
    split: str | None
    frame_times_s: np.ndarray  # (T,) video frame times, s on the audio clock
    fap_ids: tuple[int, ...]  # (F,) FAP numbers of the columns of `faps`
    faps: np.ndarray  # (T, F) FAP units, NaN where invalid
    valid: np.ndarray  # (T,) bool
    samples: np.ndarray  # (N,) mono audio in [-1, 1]
    sample_rate_hz: float

    @property
    def duration_s(self) -> float:
        return len(self.samples) / self.sample_rate_hz


@dataclass(frozen=True)
class Prediction:
    times_s: np.ndarray  # (T,) s from the first sample
    fap_ids: tuple[int, ...]  # (K,)
    values: np.ndarray  # (T, K) FAP units


class Predictor(Protocol):
    name: str
    kind: str  # "model" or "baseline"
    frame_rate_hz: float
    fap_ids: tuple[int, ...]

    def predict(self, clip: ClipData) -> Prediction: ...


def output_times(duration_s: float, frame_rate_hz: float) -> np.ndarray:
    """t_n = n / rate for every n with t_n < duration, (T,) seconds (the runtime's output frames)."""
    count = max(0, int(np.ceil(duration_s * frame_rate_hz - 1e-9)))
    return np.arange(count) / frame_rate_hz


def truth_at(clip: ClipData, times_s: np.ndarray, fap_ids: Sequence[int]) -> tuple[np.ndarray, np.ndarray]:
    """Tracked FAPs linearly interpolated to `times_s` (T,): values (T, len(fap_ids)) and valid (T,) bool.

    A time is valid when it lies within the video and the video frames it is interpolated from are valid.
    """
    columns = [clip.fap_ids.index(int(fap)) for fap in fap_ids]
    frame_times = clip.frame_times_s
    times_s = np.asarray(times_s, dtype=np.float64)
    right = np.clip(np.searchsorted(frame_times, times_s, side="right"), 1, len(frame_times) - 1)
    left = right - 1
    span = frame_times[right] - frame_times[left]
    weight = np.clip((times_s - frame_times[left]) / np.where(span > 0, span, 1.0), 0.0, 1.0)  # (T,)
    inside = (times_s >= frame_times[0]) & (times_s <= frame_times[-1])
    # A video frame with zero weight (t exactly on its neighbour) does not need to be valid.
    valid = inside & (clip.valid[left] | (weight == 1.0)) & (clip.valid[right] | (weight == 0.0))
    faps = np.nan_to_num(clip.faps[:, columns].astype(np.float64))  # invalid frames only ever get weight 0
    values = (1.0 - weight[:, None]) * faps[left] + weight[:, None] * faps[right]
    values[~valid] = 0.0
    return values, valid


@dataclass
class ModelPredictor:
    """A model file: its sidecar path, predicted with the reference runtime (`runtime.predict_faps`)."""

    sidecar_path: Path
    name: str = ""
    kind: str = "model"
    frame_rate_hz: float = 0.0
    fap_ids: tuple[int, ...] = ()
    pattern_book: dict | None = None  # {"faps", "centroids"} from the sidecar, when it has one

    def __post_init__(self) -> None:
        from speechface_training.sidecar import preset_mismatches, read_sidecar

        sidecar = read_sidecar(self.sidecar_path)
        mismatches = preset_mismatches(sidecar)
        if mismatches:
            raise EvaluationError(
                f"MODEL_PRESET_MISMATCH: {self.sidecar_path} says preset {sidecar.preset!r} (features preset "
                f"{sidecar.features.preset!r}), but " + "; ".join(mismatches) + ". Fix: re-export the model from "
                "its training run (`python -m speechface_training export --run RUN_DIR`), whose preset and "
                "features agree, or correct the sidecar's `preset`"
            )
        self.name = self.name or sidecar.name
        self.frame_rate_hz = sidecar.output.frame_rate_hz
        self.fap_ids = tuple(int(fap) for fap in sidecar.output.faps)
        if sidecar.patterns is not None:
            patterns = sidecar.json["patterns"]
            self.pattern_book = {"faps": list(patterns["faps"]), "centroids": patterns["centroids"]}

    def predict(self, clip: ClipData) -> Prediction:
        from speechface_training.prediction_cache import predict

        times_s, fap_ids, values = predict(self.sidecar_path, clip.samples, clip.sample_rate_hz)
        return Prediction(times_s, tuple(int(f) for f in fap_ids), np.asarray(values))


@dataclass
class BaselinePredictor:
    """A fitted baseline (`baselines.py`) evaluated at `frame_rate_hz` from the clip's audio energy."""

    baseline: MeanFace | EnergyJaw
    frame_rate_hz: float
    kind: str = "baseline"
    name: str = field(init=False)
    fap_ids: tuple[int, ...] = field(init=False)

    def __post_init__(self) -> None:
        self.name = self.baseline.name
        self.fap_ids = self.baseline.fap_ids

    def predict(self, clip: ClipData) -> Prediction:
        times = output_times(clip.duration_s, self.frame_rate_hz)
        log_energy = frame_log_energy(clip.samples, clip.sample_rate_hz, times)
        return Prediction(times, self.fap_ids, self.baseline.predict(log_energy))


@dataclass
class PatternOracle:
    """A reference, not a predictor: the tracked FAPs replaced by their nearest pattern (no audio used).

    It scores what a perfect pattern classifier would: the ceiling of a pattern-decoding model like `paper`.
    """

    pattern_book: dict  # {"faps", "centroids"}
    frame_rate_hz: float
    name: str = "nearest pattern of the truth"
    kind: str = "reference"
    fap_ids: tuple[int, ...] = field(init=False)

    def __post_init__(self) -> None:
        self.fap_ids = tuple(int(fap) for fap in self.pattern_book["faps"])

    def predict(self, clip: ClipData) -> Prediction:
        times = output_times(clip.duration_s, self.frame_rate_hz)
        values, _ = truth_at(clip, times, self.fap_ids)
        centroids = np.asarray(self.pattern_book["centroids"], dtype=np.float64)
        return Prediction(times, self.fap_ids, centroids[nearest_pattern(values, centroids)])


def fit_baselines(
    train_clips: Sequence[ClipData], fap_ids: Sequence[int], *, frame_rate_hz: float
) -> list[BaselinePredictor]:
    """The mean face and the energy jaw, fitted on the valid frames of `train_clips` at `frame_rate_hz`."""
    frames, energies = [], []
    for clip in train_clips:
        times = output_times(clip.duration_s, frame_rate_hz)
        values, valid = truth_at(clip, times, fap_ids)
        frames.append(values[valid])
        energies.append(frame_log_energy(clip.samples, clip.sample_rate_hz, times)[valid])
    if not frames:
        raise EvaluationError("no train clips to fit the baselines on: the prepared data needs a `train` split")
    train_frames = np.concatenate(frames)
    return [
        BaselinePredictor(MeanFace.fit(fap_ids, train_frames), frame_rate_hz),
        BaselinePredictor(EnergyJaw.fit(fap_ids, train_frames, np.concatenate(energies)), frame_rate_hz),
    ]


def _combination(fap_ids: Sequence[int], options: Sequence[tuple[tuple[int, int], float]]) -> tuple | None:
    """The first ((a, b), sign) whose FAPs are both present; the track is sign * (FAP a + FAP b)."""
    for pair, sign in options:
        if all(fap in fap_ids for fap in pair):
            return pair, sign
    return None


MOUTH_OPENING = (((4, 5), -1.0), ((51, 52), -1.0))
MOUTH_WIDTH = (((53, 54), 1.0), ((6, 7), 1.0))


def combined_track(values: np.ndarray, fap_ids: Sequence[int], definition: tuple | None) -> np.ndarray | None:
    """sign * (FAP a + FAP b) of (T, F) values, (T,); None when the definition is None."""
    if definition is None:
        return None
    (a, b), sign = definition
    ids = list(fap_ids)
    return sign * (values[:, ids.index(a)] + values[:, ids.index(b)])


@dataclass
class _SplitAccumulator:
    truth: list[np.ndarray] = field(default_factory=list)  # (T, F_eval) per clip
    estimate: list[np.ndarray] = field(default_factory=list)
    own_truth: list[np.ndarray] = field(default_factory=list)  # (T, F_own)
    own_estimate: list[np.ndarray] = field(default_factory=list)
    opening_r: list[float] = field(default_factory=list)
    width_r: list[float] = field(default_factory=list)
    lag_covariance: np.ndarray | None = None
    lag_normaliser: np.ndarray | None = None
    lags: np.ndarray | None = None
    clips: int = 0


def _summary(values: list[float]) -> dict:
    return {
        "mean": float(np.mean(values)) if values else None,
        "median": float(np.median(values)) if values else None,
        "clips": len(values),
    }


def evaluate_predictor(
    predictor: Predictor,
    clips: Sequence[ClipData],
    *,
    eval_faps: Sequence[int],
    pattern_book: dict | None,
) -> dict:
    """Metrics of one predictor on `clips`, by split; see the module docstring for each definition."""
    truth_faps = set(clips[0].fap_ids) if clips else set()
    own_faps = [fap for fap in predictor.fap_ids if fap in truth_faps]
    missing = [fap for fap in eval_faps if fap not in predictor.fap_ids]
    if missing:
        raise EvaluationError(f"{predictor.name} does not predict the evaluation FAPs {missing}: choose --faps")
    opening = _combination(eval_faps, MOUTH_OPENING)
    width = _combination(eval_faps, MOUTH_WIDTH)
    max_lag = int(round(OFFSET_SEARCH_S * predictor.frame_rate_hz))
    by_split: dict[str, _SplitAccumulator] = {}
    for clip in progress_bar(clips, desc=predictor.name, unit="clip"):
        prediction = predictor.predict(clip)
        truth_eval, valid = truth_at(clip, prediction.times_s, eval_faps)
        if not valid.any():
            continue
        columns = [prediction.fap_ids.index(fap) for fap in eval_faps]
        own_columns = [prediction.fap_ids.index(fap) for fap in own_faps]
        estimate_eval = prediction.values[:, columns]
        truth_own, _ = truth_at(clip, prediction.times_s, own_faps)
        accumulator = by_split.setdefault(str(clip.split), _SplitAccumulator())
        accumulator.clips += 1
        accumulator.truth.append(truth_eval[valid])
        accumulator.estimate.append(estimate_eval[valid])
        accumulator.own_truth.append(truth_own[valid])
        accumulator.own_estimate.append(prediction.values[valid][:, own_columns])
        for definition, bucket in ((opening, accumulator.opening_r), (width, accumulator.width_r)):
            true_track = combined_track(truth_eval[valid], eval_faps, definition)
            predicted_track = combined_track(estimate_eval[valid], eval_faps, definition)
            if true_track is not None and predicted_track is not None and len(true_track) > 2:
                r = pearson_r(true_track, predicted_track)
                if r is not None:
                    bucket.append(r)
        if opening is not None and valid.all():
            # Lags need contiguous frames; clips with a gap are left out of the offset.
            lags, covariance, normaliser = lagged_correlation(
                combined_track(estimate_eval, eval_faps, opening),
                combined_track(truth_eval, eval_faps, opening),
                max_lag_frames=max_lag,
            )
            if accumulator.lags is None:
                accumulator.lags, accumulator.lag_covariance, accumulator.lag_normaliser = lags, covariance, normaliser
            else:
                accumulator.lag_covariance = accumulator.lag_covariance + covariance
                accumulator.lag_normaliser = accumulator.lag_normaliser + normaliser

    results = {}
    for split, accumulator in by_split.items():
        truth = np.concatenate(accumulator.truth)
        estimate = np.concatenate(accumulator.estimate)
        own_truth = np.concatenate(accumulator.own_truth)
        own_estimate = np.concatenate(accumulator.own_estimate)
        offset_frames = (
            best_lag(accumulator.lags, accumulator.lag_covariance, accumulator.lag_normaliser)
            if accumulator.lags is not None
            else None
        )
        pattern_accuracy, pattern_faps_used = None, 0
        shared = [i for i, fap in enumerate(pattern_book["faps"]) if int(fap) in own_faps] if pattern_book else []
        if shared:
            book_faps = [int(pattern_book["faps"][i]) for i in shared]
            book_truth, _ = _columns_of(own_truth, own_faps, book_faps)
            book_estimate, _ = _columns_of(own_estimate, own_faps, book_faps)
            centroids = np.asarray(pattern_book["centroids"], dtype=np.float64)[:, shared]
            pattern_accuracy = float(
                np.mean(nearest_pattern(book_truth, centroids) == nearest_pattern(book_estimate, centroids))
            )
            pattern_faps_used = len(book_faps)
        results[split] = {
            "clips": accumulator.clips,
            "frames": int(len(truth)),
            "error_square": error_square(truth, estimate),
            "rms_frame_error_fap": rms_frame_error(truth, estimate),
            "error_square_own_faps": error_square(own_truth, own_estimate),
            "rmse_per_fap": {
                str(fap): float(value)
                for fap, value in zip(own_faps, rmse_per_column(own_truth, own_estimate), strict=True)
            },
            "mouth_opening_r": _summary(accumulator.opening_r),
            "mouth_width_r": _summary(accumulator.width_r),
            "pattern_accuracy": pattern_accuracy,
            "pattern_faps_used": pattern_faps_used,
            "offset_ms": None if offset_frames is None else 1000.0 * offset_frames / predictor.frame_rate_hz,
        }
    return {
        "name": predictor.name,
        "kind": predictor.kind,
        "frame_rate_hz": predictor.frame_rate_hz,
        "faps": list(predictor.fap_ids),
        "scored_faps": own_faps,
        "splits": results,
    }


def _columns_of(
    values: np.ndarray, fap_ids: Sequence[int], wanted: Sequence[int]
) -> tuple[np.ndarray | None, list[int]]:
    ids = list(fap_ids)
    if not all(int(fap) in ids for fap in wanted):
        return None, []
    columns = [ids.index(int(fap)) for fap in wanted]
    return values[:, columns], columns


def evaluation_faps(models: Sequence[Predictor], truth_faps: Sequence[int], requested: Sequence[int] | None) -> list:
    """The FAPs of Table 2: `requested`, or the translation FAPs every model predicts and the data tracks."""
    if requested:
        absent = [fap for fap in requested if fap not in truth_faps]
        if absent:
            raise EvaluationError(f"FAPs {absent} are not tracked in the prepared data ({list(truth_faps)})")
        return [int(fap) for fap in requested]
    from speechface_training.cluster import rotation_fap_ids

    rotations = rotation_fap_ids()
    faps = [int(fap) for fap in truth_faps if int(fap) not in rotations]
    for model in models:
        faps = [fap for fap in faps if fap in model.fap_ids]
    if not faps:
        raise EvaluationError("the models given share no FAP with each other and the data: pass --faps")
    return faps
