"""The reference runtime end to end on the committed random-weight fixture models (tests/fixtures/models)."""

import math
from pathlib import Path

import numpy as np
import onnxruntime
import pytest

from speechface_training.features import causal_normalize, extract_features, global_normalize
from speechface_training.runtime import RuntimeInputError, load_sidecar, predict_faps

FIXTURES = Path(__file__).resolve().parents[2] / "tests" / "fixtures" / "models"


def _voiced_signal(duration_s: float, rate_hz: int) -> np.ndarray:
    """A vowel-like buzz (120 Hz harmonics) switching on and off every 0.25 s, at 0.3 peak."""
    t = np.arange(int(duration_s * rate_hz)) / rate_hz
    buzz = sum(np.sin(2 * np.pi * 120 * k * t) / k for k in range(1, 20))
    gate = (np.floor(t / 0.25) % 2 == 0).astype(float)
    return 0.3 * buzz / np.max(np.abs(buzz)) * gate


@pytest.fixture(params=["random-paper", "random-default"])
def sidecar_path(request):
    return FIXTURES / f"{request.param}.json"


def test_prediction_has_one_frame_per_output_time_inside_the_signal(sidecar_path):
    sidecar = load_sidecar(sidecar_path)
    signal = _voiced_signal(1.3, 44_100)
    track = predict_faps(sidecar_path, signal, 44_100)
    rate = sidecar.output.frame_rate_hz
    count = math.ceil(1.3 * rate - 1e-9)
    assert track.values.shape == (count, len(sidecar.output.faps))
    np.testing.assert_allclose(track.times_s, np.arange(count) / rate)
    assert tuple(track.fap_ids.tolist()) == sidecar.output.faps
    assert np.all(np.isfinite(track.values))


def test_every_frame_is_the_model_on_the_window_the_contract_defines(sidecar_path):
    """Recompute frame by frame from the contract's formulae, independently of runtime.py's vectorised code."""
    sidecar = load_sidecar(sidecar_path)
    config = sidecar.features
    signal = _voiced_signal(0.9, 16_000)
    track = predict_faps(sidecar_path, signal, 16_000)
    raw = extract_features(signal, 16_000, config)
    spec = sidecar.normalization
    mean, std = spec.mean, spec.std
    if spec.kind == "global":
        normalised = global_normalize(raw, config, mean=mean, std=std)
    else:
        normalised = causal_normalize(raw, config, prior_mean=mean, prior_std=std)[0]
    session = onnxruntime.InferenceSession(str(FIXTURES / sidecar.model_file), providers=["CPUExecutionProvider"])
    past, future = sidecar.past_frames, sidecar.future_frames
    window, hop, rate = config.windowLengthSamples, config.hopLengthSamples, config.sampleRateHz
    for n in range(len(track.times_s)):
        centre = round((n / sidecar.output.frame_rate_hz * rate - window / 2) / hop)
        rows = [min(max(i, 0), raw.shape[0] - 1) for i in range(centre - past, centre + future + 1)]
        (output,) = session.run(["output"], {"features": normalised[rows][None].astype(np.float32)})
        if sidecar.decode_kind == "direct":
            np.testing.assert_allclose(track.raw_values[n], output[0], rtol=1e-4, atol=1e-3)
        else:
            code = int("".join("1" if p >= 0.5 else "0" for p in output[0]), 2)
            pattern = min(code, len(sidecar.patterns.centroids) - 1)
            assert track.pattern_indices[n] == pattern
            np.testing.assert_allclose(track.raw_values[n], sidecar.patterns.centroids[pattern])


def test_the_paper_fixture_smooths_decoded_patterns_with_a_three_frame_average():
    track = predict_faps(FIXTURES / "random-paper.json", _voiced_signal(1.0, 8040), 8040)
    expected = (track.raw_values[3] + track.raw_values[4] + track.raw_values[5]) / 3
    np.testing.assert_allclose(track.values[4], expected)


def test_a_signal_shorter_than_one_analysis_window_gives_no_frames(sidecar_path):
    track = predict_faps(sidecar_path, np.zeros(50), 44_100)
    assert track.values.shape == (0, len(track.fap_ids))


def test_silence_gives_finite_frames(sidecar_path):
    track = predict_faps(sidecar_path, np.zeros(22_050), 44_100)
    assert track.values.shape[0] > 0 and np.all(np.isfinite(track.values))


def test_a_missing_or_foreign_sidecar_gets_a_typed_error(tmp_path):
    with pytest.raises(RuntimeInputError, match="MODEL_NOT_FOUND"):
        predict_faps(tmp_path / "absent.json", np.zeros(1000), 16_000)
    foreign = tmp_path / "foreign.json"
    foreign.write_text('{"format": "speechface-model", "formatVersion": 2}')
    with pytest.raises(RuntimeInputError, match="formatVersion 2"):
        predict_faps(foreign, np.zeros(1000), 16_000)
