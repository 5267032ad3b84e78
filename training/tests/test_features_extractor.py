import numpy as np
import pytest

from speechface_training.features import (
    FeatureError,
    extract_features,
    extract_features_at_rate,
    feature_dimension,
    frame_count,
    preset_config,
    resample_to_rate,
)
from speechface_training.golden import golden_signal

PRESETS = ["paper", "default"]


@pytest.mark.parametrize("preset", PRESETS)
def test_frame_count_follows_the_contract_formula(preset):
    config = preset_config(preset)
    window, hop = config.windowLengthSamples, config.hopLengthSamples
    for samples in [0, window - 1, window, window + hop - 1, window + hop, 5000]:
        features = extract_features_at_rate(np.zeros(samples), config)
        assert features.shape == (
            max(0, (samples - window) // hop + 1) if samples >= window else 0,
            18 if preset == "paper" else 39,
        )
        assert features.shape[0] == frame_count(samples, window, hop)


@pytest.mark.parametrize("preset", PRESETS)
def test_features_of_a_frame_do_not_depend_on_audio_after_its_end(preset):
    # No feature looks ahead (feature_lookahead_seconds = 0): rewriting the future leaves past frames unchanged.
    config = preset_config(preset)
    speech = golden_signal("speech", config.sampleRateHz).astype(np.float64)
    cut_frame = 150
    cut_sample = cut_frame * config.hopLengthSamples + config.windowLengthSamples  # end of frame 150
    altered = speech.copy()
    altered[cut_sample:] = np.random.default_rng(0).uniform(-1, 1, altered.shape[0] - cut_sample)
    original, changed = extract_features_at_rate(speech, config), extract_features_at_rate(altered, config)
    np.testing.assert_array_equal(original[: cut_frame + 1], changed[: cut_frame + 1])
    assert not np.allclose(original[cut_frame + 1 :], changed[cut_frame + 1 :])


@pytest.mark.parametrize("preset", PRESETS)
@pytest.mark.parametrize("signal", ["silence", "white-noise", "sine-sweep", "clipped", "speech"])
def test_every_fixture_signal_gives_finite_features(preset, signal):
    config = preset_config(preset)
    features = extract_features_at_rate(golden_signal(signal, config.sampleRateHz).astype(np.float64), config)
    assert features.shape[1] == feature_dimension(config)
    assert np.all(np.isfinite(features))


def test_speech_energy_and_voicing_follow_the_word_alignment():
    # bbaf3s: silence until 0.71 s, words to 1.87 s (GRID alignment)
    config = preset_config("default")
    features = extract_features_at_rate(golden_signal("speech", 16000.0).astype(np.float64), config)
    centres_s = (np.arange(features.shape[0]) * 160 + 200) / 16000.0
    speech, silence = (centres_s > 0.75) & (centres_s < 1.85), (centres_s < 0.6) | (centres_s > 2.0)
    energy = features[:, -1]
    assert np.median(energy[speech]) > np.median(energy[silence]) + 20.0  # dB
    voiced = features[:, -3] > 0
    assert voiced[speech].mean() > 0.4 and voiced[silence].mean() < 0.05


def test_audio_at_another_rate_is_resampled_to_the_preset_rate_first():
    config = preset_config("paper")
    t = np.arange(44100) / 44100.0
    tone = 0.3 * np.sin(2 * np.pi * 180.0 * t)
    ours = extract_features(tone, 44100.0, config)
    expected = extract_features_at_rate(resample_to_rate(tone, 44100.0, 8040.0), config)
    np.testing.assert_array_equal(ours, expected)
    np.testing.assert_allclose(2 ** ours[5:, 16] * 50.0, 180.0, rtol=5e-3)  # f0 column back to Hz


def test_resampling_keeps_a_tone_and_the_duration():
    t = np.arange(16000) / 16000.0
    resampled = resample_to_rate(np.sin(2 * np.pi * 440.0 * t), 16000.0, 8040.0)
    assert resampled.shape == (8040,)
    reference = np.sin(2 * np.pi * 440.0 * np.arange(8040) / 8040.0)
    np.testing.assert_allclose(resampled[200:-200], reference[200:-200], atol=3e-3)  # Kaiser passband ripple


@pytest.mark.parametrize(
    ("samples", "code", "hint"),
    [
        (np.zeros((100, 2)), "INVALID_SAMPLE_TYPE", "mix channels down"),
        (np.zeros(100, dtype=np.int16), "INVALID_SAMPLE_TYPE", "32768"),
        (np.array([0.0, np.nan, 0.0]), "NON_FINITE_SAMPLES", "sample 1"),
        (np.full(500, 2000.0), "SAMPLES_OUT_OF_RANGE", "32768"),
    ],
)
def test_bad_audio_is_refused_with_a_typed_error_naming_the_fix(samples, code, hint):
    with pytest.raises(FeatureError, match=hint) as excinfo:
        extract_features(samples, 16000.0, preset_config("default"))
    assert excinfo.value.code == code


@pytest.mark.parametrize("rate", [0.0, -8000.0, float("nan")])
def test_bad_sample_rate_is_refused(rate):
    with pytest.raises(FeatureError) as excinfo:
        extract_features(np.zeros(1000), rate, preset_config("default"))
    assert excinfo.value.code == "UNSUPPORTED_SAMPLE_RATE"
