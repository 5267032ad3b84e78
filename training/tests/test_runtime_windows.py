import numpy as np
import pytest

from speechface_training.runtime import (
    RuntimeInputError,
    assemble_windows,
    centre_feature_frames,
    check_audio,
    output_frame_count,
    resample,
)


def test_centre_frames_follow_the_contract_formula_for_the_paper_timing():
    # 8040 Hz, window 156, hop 90, 15 fps: c_n = round((n/15·8040 − 78)/90)
    centres = centre_feature_frames(4, frame_rate_hz=15, sample_rate_hz=8040, window=156, hop=90)
    expected = [round((n / 15 * 8040 - 78) / 90) for n in range(4)]
    assert centres.tolist() == expected == [-1, 5, 11, 17]


def test_centre_frames_round_half_to_even_like_python():
    # t·sr − window/2 = 1.5 hops and 2.5 hops exactly: Python rounds both to 2
    centres = centre_feature_frames(3, frame_rate_hz=100, sample_rate_hz=1000, window=10, hop=10)
    # n=0: (0 − 5)/10 = −0.5 → −0; n=1: (10 − 5)/10 = 0.5 → 0; n=2: (20 − 5)/10 = 1.5 → 2
    assert centres.tolist() == [0, 0, 2]


def test_window_indices_are_clamped_so_edge_frames_repeat():
    frames = np.arange(5, dtype=np.float64)[:, None] * np.array([[1.0, -1.0]])  # (5, 2): frame i holds (i, −i)
    windows = assemble_windows(frames, np.array([0, 4]), past_frames=2, future_frames=1)
    assert windows.shape == (2, 4, 2)
    assert windows[0, :, 0].tolist() == [0, 0, 0, 1]
    assert windows[1, :, 0].tolist() == [2, 3, 4, 4]
    assert windows.dtype == np.float32


def test_output_frames_are_those_inside_the_signal_and_none_without_a_feature_frame():
    assert output_frame_count(3 * 8040, sample_rate_hz=8040, frame_rate_hz=15, feature_frames=10) == 45
    assert output_frame_count(3 * 8040 - 1, sample_rate_hz=8040, frame_rate_hz=15, feature_frames=10) == 45
    assert output_frame_count(3 * 8040 + 1, sample_rate_hz=8040, frame_rate_hz=15, feature_frames=10) == 46
    assert output_frame_count(100, sample_rate_hz=8040, frame_rate_hz=15, feature_frames=0) == 0


def test_resampling_keeps_a_passband_tone_and_the_duration():
    rate_in, rate_out = 44_100, 8_040
    t = np.arange(rate_in) / rate_in
    out = resample(np.sin(2 * np.pi * 440 * t), rate_in, rate_out)
    assert abs(len(out) - rate_out) <= 1
    reference = np.sin(2 * np.pi * 440 * np.arange(len(out)) / rate_out)
    middle = slice(200, len(out) - 200)
    assert np.max(np.abs(out[middle] - reference[middle])) < 0.01


def test_bad_audio_gets_a_typed_error_naming_the_problem():
    with pytest.raises(RuntimeInputError, match="NaN"):
        check_audio(np.array([0.0, np.nan]), 16_000)
    with pytest.raises(RuntimeInputError, match="mono"):
        check_audio(np.zeros((10, 2)), 16_000)
    with pytest.raises(RuntimeInputError, match="integer PCM"):
        check_audio(np.zeros(10, dtype=np.int16), 16_000)
    with pytest.raises(RuntimeInputError, match="sample rate"):
        check_audio(np.zeros(10), 0)
    with pytest.raises(RuntimeInputError, match="outside"):
        check_audio(np.full(10, 3000.0), 16_000)  # integer PCM values passed as float: a wrong scale
