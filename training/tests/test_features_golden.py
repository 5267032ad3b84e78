"""The committed golden vectors (tests/fixtures/golden) are what the code computes now."""

import numpy as np
import pytest

from speechface_training.features import causal_normalize, extract_features_at_rate, global_normalize, preset_config
from speechface_training.features.config import max_yin_lag, min_yin_lag, pitch_history_samples
from speechface_training.features.energy import log_energy_db
from speechface_training.features.framing import frame_signal, frames_with_history
from speechface_training.features.pitch import cumulative_mean_normalized, yin_difference, yin_pick
from speechface_training.golden import (
    GOLDEN_SIGNAL_NAMES,
    REPOSITORY_ROOT,
    golden_file_name,
    golden_signal,
    normalization_statistics,
    read_golden,
)

GOLDEN_DIR = REPOSITORY_ROOT / "tests" / "fixtures" / "golden"
CASES = [(preset, signal) for preset in ("paper", "default") for signal in GOLDEN_SIGNAL_NAMES]


def assert_within_golden_tolerance(actual, golden):
    assert actual.shape == golden.shape
    np.testing.assert_allclose(actual, golden.astype(np.float64), rtol=1e-5, atol=1e-5)


@pytest.mark.parametrize(("preset", "signal"), CASES)
def test_committed_golden_samples_are_what_the_signal_generator_makes(preset, signal):
    golden = read_golden(GOLDEN_DIR / golden_file_name(preset, signal))
    regenerated = golden_signal(signal, preset_config(preset).sampleRateHz)
    np.testing.assert_allclose(regenerated, golden["samples"], atol=1e-6)


@pytest.mark.parametrize(("preset", "signal"), CASES)
def test_committed_golden_features_are_what_the_extractor_computes(preset, signal):
    golden = read_golden(GOLDEN_DIR / golden_file_name(preset, signal))
    config = preset_config(preset)
    assert golden["features"] == config.to_dict()
    raw = extract_features_at_rate(golden["samples"].astype(np.float64), config)
    assert raw.shape == (golden["frameCount"], golden["featureDimension"])
    assert_within_golden_tolerance(raw, golden["raw"])
    mean = np.array(golden["normalization"]["mean"])
    std = np.array(golden["normalization"]["std"])
    causal, _ = causal_normalize(raw, config, prior_mean=mean, prior_std=std)
    assert_within_golden_tolerance(causal, golden["causalNormalized"])
    assert_within_golden_tolerance(global_normalize(raw, config, mean=mean, std=std), golden["globalNormalized"])


@pytest.mark.parametrize("preset", ["paper", "default"])
def test_committed_normalization_statistics_are_those_of_the_speech_clip(preset):
    golden = read_golden(GOLDEN_DIR / golden_file_name(preset, "speech"))
    mean, std = normalization_statistics(preset)
    np.testing.assert_allclose(golden["normalization"]["mean"], mean, rtol=1e-6)
    np.testing.assert_allclose(golden["normalization"]["std"], std, rtol=1e-6)


@pytest.mark.parametrize(("preset", "signal"), CASES)
def test_no_golden_frame_sits_on_a_voicing_decision_edge(preset, signal):
    # The README promises a float64 port makes the same F0 decisions: no d' within 1e-6 of the threshold,
    # no energy within 1e-6 dB of the voicing gate, no near-tie between dip candidates.
    config = preset_config(preset)
    samples = read_golden(GOLDEN_DIR / golden_file_name(preset, signal))["samples"].astype(np.float64)
    window, hop = config.windowLengthSamples, config.hopLengthSamples
    history = frames_with_history(samples, window, hop, pitch_history_samples(config))
    normalized = cumulative_mean_normalized(yin_difference(history, window_length=window, max_lag=max_yin_lag(config)))
    chosen, _ = yin_pick(
        normalized, min_lag=min_yin_lag(config), max_lag=max_yin_lag(config), threshold=config.pitch.threshold
    )
    search = normalized[:, min_yin_lag(config) : max_yin_lag(config) + 1]
    assert np.min(np.abs(search - config.pitch.threshold)) > 1e-6
    energy_db = log_energy_db(frame_signal(samples, window, hop), floor_db=config.energy.floorDb)
    assert np.min(np.abs(energy_db - config.pitch.minEnergyDb)) > 1e-6
    steps = np.abs(np.diff(search, axis=-1))  # a dip walk or argmin decided by a near-tie would be fragile
    nonzero_steps = steps[steps > 0]  # exact ties (digital silence: d' = 1 everywhere) resolve to the first lag
    assert nonzero_steps.size == 0 or np.min(nonzero_steps) > 1e-9
    assert chosen.shape == (energy_db.shape[0],)
