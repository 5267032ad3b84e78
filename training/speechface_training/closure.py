"""Closure and rest metrics: do the lips meet at /p b m/, open on open vowels, and rest in silence?

Inputs are tracks sampled at frame times `times_s` (N,) seconds and phone segments (phones/timing.py) of the
same audio. Each phone is read at its midpoint, linearly interpolated between frames.
- `closure_auc`: P(opening at a random open-vowel midpoint > opening at a random /p b m/ midpoint), ties count
  half (the Mann-Whitney statistic); 1 = every closure below every open vowel, 0.5 = chance.
- `closure_depth_percent`: median opening at bilabial midpoints as % of the median at open-vowel midpoints
  (0 % = lips meet; the goal of issue 9 is ≤ 15 %).
- `labiodental_auc`: as the closure AUC with /f v/ in place of /p b m/ (the lower lip tucks under the teeth).
- `rounding_width_auc`: P(mouth width at a spread vowel /iy ih eh ey/ > at /uw w/); `rounding_protrusion_auc`:
  P(lip protrusion at /uw w/ > at a spread vowel).
- `rest_residual`: in pauses (silence segments ≥ `min_pause_s`), |opening| as % of MNS0 once `settle_s` has
  passed since speech ended (median over those frames), and the time after speech ends until |opening| is within
  `tolerance_percent` of MNS0 and stays there to the end of the pause.
- `opening_spread`: per voice, the mean and the 5-95 % range of opening over speech frames.
FAP units for the lips are MNS/1024 (MNS0 = 1024 units), so 2 % of MNS0 is 20.48 units.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from speechface_training.phones.timing import (
    BILABIALS,
    LABIODENTALS,
    OPEN_VOWELS,
    ROUNDED,
    SILENCE,
    SPREAD_VOWELS,
    PhoneSegment,
)

FAP_UNITS_PER_MNS0 = 1024.0  # lip FAPs are in MNS/1024
REST_TOLERANCE_PERCENT = 2.0  # of MNS0: issue 9's "stays within 2 % of MNS0"
REST_SETTLE_S = 0.150  # issue 9's "returns to the closed neutral within 150 ms"
MIN_PAUSE_S = 0.300  # shorter silences are closures or gaps between words, not rests


class ClosureMetricError(ValueError):
    """Tracks and phones that cannot be scored; the message says what is missing."""


def _check_track(times_s: np.ndarray, track: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    times_s = np.asarray(times_s, dtype=np.float64)
    track = np.asarray(track, dtype=np.float64)
    if times_s.ndim != 1 or track.shape != times_s.shape or times_s.size < 2:
        raise ClosureMetricError(f"times (N,) and track (N,) with N ≥ 2, got {times_s.shape} and {track.shape}")
    if not (np.all(np.isfinite(track)) and np.all(np.diff(times_s) > 0)):
        raise ClosureMetricError("the track must be finite and its times increasing")
    return times_s, track


def values_at_midpoints(
    times_s: np.ndarray, track: np.ndarray, segments: Sequence[PhoneSegment], phones: frozenset[str]
) -> np.ndarray:
    """(M,) track values at the midpoints of the segments whose phone is in `phones` (within the track's time)."""
    times_s, track = _check_track(times_s, track)
    midpoints = np.array(
        [s.midpoint_s for s in segments if s.phone in phones and times_s[0] <= s.midpoint_s <= times_s[-1]]
    )
    return np.interp(midpoints, times_s, track) if midpoints.size else np.zeros(0)


def rank_auc(higher: np.ndarray, lower: np.ndarray) -> float:
    """P(a random value of `higher` > a random value of `lower`), ties half: the Mann-Whitney U / (P·Q)."""
    higher, lower = np.asarray(higher, dtype=np.float64), np.asarray(lower, dtype=np.float64)
    if higher.size == 0 or lower.size == 0:
        raise ClosureMetricError(f"need values in both groups, got {higher.size} and {lower.size}: use longer text")
    greater = (higher[:, None] > lower[None, :]).sum()
    ties = (higher[:, None] == lower[None, :]).sum()
    return float((greater + 0.5 * ties) / (higher.size * lower.size))


@dataclass(frozen=True)
class MidpointValues:
    """Track values at the midpoints of each phone class, pooled over utterances: (M,) arrays."""

    open_vowels: np.ndarray
    bilabials: np.ndarray
    labiodentals: np.ndarray
    rounded: np.ndarray
    spread: np.ndarray

    @staticmethod
    def of(times_s: np.ndarray, track: np.ndarray, segments: Sequence[PhoneSegment]) -> MidpointValues:
        return MidpointValues(
            *(values_at_midpoints(times_s, track, segments, group) for group in _CLASSES),
        )

    @staticmethod
    def pooled(parts: Sequence[MidpointValues]) -> MidpointValues:
        if not parts:
            raise ClosureMetricError("no utterances to pool")
        return MidpointValues(
            *(np.concatenate([getattr(part, name) for part in parts]) for name in MidpointValues.__dataclass_fields__)
        )


_CLASSES = (OPEN_VOWELS, BILABIALS, LABIODENTALS, ROUNDED, SPREAD_VOWELS)


def closure_auc(opening: MidpointValues) -> float:
    return rank_auc(opening.open_vowels, opening.bilabials)


def closure_depth_percent(opening: MidpointValues) -> float:
    """Median opening at /p b m/ as % of the median at open vowels (needs a positive open-vowel median)."""
    open_median = float(np.median(opening.open_vowels)) if opening.open_vowels.size else 0.0
    if opening.bilabials.size == 0 or open_median <= 0:
        raise ClosureMetricError(
            f"closure depth needs bilabials and a positive open-vowel median opening, got {opening.bilabials.size} "
            f"bilabials and median {open_median:.3g}: the mouth never opens on open vowels"
        )
    return 100.0 * float(np.median(opening.bilabials)) / open_median


def labiodental_auc(opening: MidpointValues) -> float:
    return rank_auc(opening.open_vowels, opening.labiodentals)


def rounding_width_auc(width: MidpointValues) -> float:
    return rank_auc(width.spread, width.rounded)


def rounding_protrusion_auc(protrusion: MidpointValues) -> float:
    return rank_auc(protrusion.rounded, protrusion.spread)


@dataclass(frozen=True)
class RestResidual:
    pauses: int  # pauses scored
    residual_percent_mns0: float  # median |opening| over settled pause frames, % of MNS0
    median_return_s: float | None  # median time to come within tolerance after speech ends; None if none did
    returned_fraction: float  # share of pauses where the mouth came within tolerance and stayed


def pauses_after_speech(segments: Sequence[PhoneSegment], *, min_pause_s: float = MIN_PAUSE_S) -> list[PhoneSegment]:
    """Silence segments of at least `min_pause_s` that follow speech (the leading silence has no speech to end)."""
    pauses = []
    for index, segment in enumerate(segments):
        if segment.phone == SILENCE and index > 0 and segment.end_s - segment.start_s >= min_pause_s:
            pauses.append(segment)
    return pauses


@dataclass(frozen=True)
class PauseRest:
    settled_abs_opening: np.ndarray  # (K,) |opening| in FAP units at frames ≥ settle_s into the pause
    return_s: float | None  # seconds from the pause's start to within tolerance for good; None if never


def pause_rests(
    times_s: np.ndarray,
    opening: np.ndarray,
    segments: Sequence[PhoneSegment],
    *,
    settle_s: float = REST_SETTLE_S,
    tolerance_percent: float = REST_TOLERANCE_PERCENT,
    min_pause_s: float = MIN_PAUSE_S,
) -> list[PauseRest]:
    times_s, opening = _check_track(times_s, opening)
    tolerance = tolerance_percent / 100.0 * FAP_UNITS_PER_MNS0
    rests = []
    for pause in pauses_after_speech(segments, min_pause_s=min_pause_s):
        inside = (times_s >= pause.start_s) & (times_s < pause.end_s)
        if inside.sum() < 2:
            continue
        pause_times, pause_abs = times_s[inside], np.abs(opening[inside])
        outside = np.flatnonzero(pause_abs > tolerance)
        if outside.size == 0:
            return_s: float | None = 0.0
        elif outside[-1] == pause_abs.size - 1:
            return_s = None  # still open at the end of the pause
        else:
            return_s = float(pause_times[outside[-1] + 1] - pause.start_s)
        settled = pause_abs[pause_times >= pause.start_s + settle_s]
        rests.append(PauseRest(settled, return_s))
    return rests


def rest_residual(rests: Sequence[PauseRest]) -> RestResidual:
    """Pooled over pauses (of one voice or one utterance)."""
    settled = [rest.settled_abs_opening for rest in rests if rest.settled_abs_opening.size]
    if not settled:
        raise ClosureMetricError(f"no pause of ≥ {MIN_PAUSE_S} s after speech to measure the rest in: add pauses")
    returns = [rest.return_s for rest in rests if rest.return_s is not None]
    return RestResidual(
        pauses=len(rests),
        residual_percent_mns0=100.0 * float(np.median(np.concatenate(settled))) / FAP_UNITS_PER_MNS0,
        median_return_s=float(np.median(returns)) if returns else None,
        returned_fraction=len(returns) / len(rests),
    )


def speech_values(times_s: np.ndarray, track: np.ndarray, segments: Sequence[PhoneSegment]) -> np.ndarray:
    """(K,) track values at frames inside non-silence segments."""
    times_s, track = _check_track(times_s, track)
    mask = np.zeros(times_s.shape, dtype=bool)
    for segment in segments:
        if segment.phone != SILENCE:
            mask |= (times_s >= segment.start_s) & (times_s < segment.end_s)
    return track[mask]


@dataclass(frozen=True)
class OpeningSpread:
    mean: float  # mean opening over speech frames, in the track's units
    range_5_95: float  # 95th minus 5th percentile over speech frames


def opening_spread(values: np.ndarray) -> OpeningSpread:
    values = np.asarray(values, dtype=np.float64)
    if values.size == 0:
        raise ClosureMetricError("no speech frames to measure the spread of")
    low, high = np.percentile(values, [5, 95])
    return OpeningSpread(mean=float(values.mean()), range_5_95=float(high - low))
