"""Closure and rest metrics on synthetic tracks whose answers are known."""

import numpy as np
import pytest

from speechface_training.closure import (
    FAP_UNITS_PER_MNS0,
    ClosureMetricError,
    MidpointValues,
    closure_auc,
    closure_depth_percent,
    labiodental_auc,
    opening_spread,
    pause_rests,
    rank_auc,
    rest_residual,
    rounding_protrusion_auc,
    rounding_width_auc,
    speech_values,
)
from speechface_training.phones.timing import PhoneSegment

# Phones of 0.1 s each after a 0.2 s leading silence, then a 0.5 s pause.
PHONES = ["AA", "B", "AE", "M", "AO", "P", "F", "AY", "V", "UW", "IY", "W", "EH"]
SEGMENTS = (
    [PhoneSegment(0.0, 0.2, "SIL")]
    + [PhoneSegment(0.2 + 0.1 * i, 0.3 + 0.1 * i, phone) for i, phone in enumerate(PHONES)]
    + [PhoneSegment(0.2 + 0.1 * len(PHONES), 0.7 + 0.1 * len(PHONES), "SIL")]
)
TIMES_S = 0.005 + np.arange(0, 2.0, 0.01)  # (200,) 100 Hz, frame centres off the phone edges


def _track(levels: dict[str, float], default: float = 0.0) -> np.ndarray:
    """Piecewise-constant track: each phone's level over its segment."""
    track = np.full(TIMES_S.shape, default)
    for segment in SEGMENTS:
        inside = (TIMES_S >= segment.start_s) & (TIMES_S < segment.end_s)
        track[inside] = levels.get(segment.phone, default)
    return track


def test_rank_auc_counts_wins_and_half_ties():
    assert rank_auc(np.array([2.0, 3.0]), np.array([1.0])) == pytest.approx(1.0)
    assert rank_auc(np.array([1.0]), np.array([2.0, 3.0])) == pytest.approx(0.0)
    assert rank_auc(np.array([1.0, 3.0]), np.array([1.0, 2.0])) == pytest.approx((0.5 + 1 + 1 + 0) / 4)


def test_rank_auc_with_an_empty_group_raises():
    with pytest.raises(ClosureMetricError, match="both groups"):
        rank_auc(np.array([1.0]), np.zeros(0))


def test_lips_that_close_on_bilabials_score_auc_one_and_depth_ten_percent():
    opening = _track({"AA": 400, "AE": 400, "AO": 400, "AY": 400, "B": 40, "M": 40, "P": 40}, default=200)
    values = MidpointValues.of(TIMES_S, opening, SEGMENTS)
    assert values.open_vowels.size == 4 and values.bilabials.size == 3
    assert closure_auc(values) == pytest.approx(1.0)
    assert closure_depth_percent(values) == pytest.approx(10.0)


def test_lips_open_on_bilabials_score_auc_zero():
    opening = _track({"B": 500, "M": 500, "P": 500}, default=100)
    assert closure_auc(MidpointValues.of(TIMES_S, opening, SEGMENTS)) == pytest.approx(0.0)


def test_closure_depth_without_an_open_mouth_raises():
    with pytest.raises(ClosureMetricError, match="never opens"):
        closure_depth_percent(MidpointValues.of(TIMES_S, np.zeros_like(TIMES_S), SEGMENTS))


def test_labiodentals_below_open_vowels_score_one():
    opening = _track({"AA": 300, "AE": 300, "AO": 300, "AY": 300, "F": 50, "V": 60}, default=150)
    assert labiodental_auc(MidpointValues.of(TIMES_S, opening, SEGMENTS)) == pytest.approx(1.0)


def test_rounded_phones_narrow_and_protrude():
    width = _track({"UW": -100, "W": -80, "IY": 120, "EH": 90}, default=0)
    protrusion = _track({"UW": 150, "W": 120, "IY": -20, "EH": 0}, default=0)
    assert rounding_width_auc(MidpointValues.of(TIMES_S, width, SEGMENTS)) == pytest.approx(1.0)
    assert rounding_protrusion_auc(MidpointValues.of(TIMES_S, protrusion, SEGMENTS)) == pytest.approx(1.0)


def test_a_mouth_that_closes_in_100_ms_and_stays_closed_has_no_residual():
    pause = SEGMENTS[-1]
    opening = _track({phone: 300 for phone in PHONES})
    after = TIMES_S >= pause.start_s
    opening[after] = np.maximum(0.0, 300.0 * (1.0 - (TIMES_S[after] - pause.start_s) / 0.1))  # 0 from 0.1 s on
    result = rest_residual(pause_rests(TIMES_S, opening, SEGMENTS))
    assert result.pauses == 1 and result.returned_fraction == 1.0
    assert result.residual_percent_mns0 == pytest.approx(0.0)
    # Within 2 % of MNS0 (20.48 units) once 300 (1 - t/0.1) ≤ 20.48: t ≥ 0.0932 s, the frame at 0.10 s.
    assert result.median_return_s == pytest.approx(0.10, abs=0.011)


def test_a_mouth_left_open_in_silence_reports_its_residual_and_never_returns():
    opening = _track({phone: 300 for phone in PHONES}, default=0.10 * FAP_UNITS_PER_MNS0)  # 10 % of MNS0
    result = rest_residual(pause_rests(TIMES_S, opening, SEGMENTS))
    assert result.residual_percent_mns0 == pytest.approx(10.0)
    assert result.median_return_s is None and result.returned_fraction == 0.0


def test_the_leading_silence_is_not_a_rest():
    segments = SEGMENTS[:-1]  # no pause after speech
    with pytest.raises(ClosureMetricError, match="no pause"):
        rest_residual(pause_rests(TIMES_S, np.zeros_like(TIMES_S), segments))


def test_spread_is_the_mean_and_5_to_95_range_of_speech_frames():
    opening = _track({phone: 100.0 + 10 * i for i, phone in enumerate(PHONES)}, default=-999)
    spread = opening_spread(speech_values(TIMES_S, opening, SEGMENTS))
    levels = np.repeat(100.0 + 10 * np.arange(len(PHONES)), 10)  # 10 frames a phone
    assert spread.mean == pytest.approx(levels.mean())
    assert spread.range_5_95 == pytest.approx(np.percentile(levels, 95) - np.percentile(levels, 5))
