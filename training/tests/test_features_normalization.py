import numpy as np
import pytest

from speechface_training.features import (
    FeatureError,
    causal_normalize,
    feature_statistics,
    global_normalize,
    preset_config,
)
from speechface_training.features.normalization import forgetting_factor

CONFIG = preset_config("default")  # 10 ms hop, 2 s time constant, 1 s prior weight


def test_forgetting_factor_follows_the_time_constant():
    assert forgetting_factor(CONFIG) == pytest.approx(np.exp(-0.01 / 2.0))


def test_causal_normaliser_equals_the_explicit_exponentially_weighted_statistics():
    rng = np.random.default_rng(0)
    features = rng.normal(3.0, 2.0, (50, 3))
    prior_mean, prior_std = np.array([0.0, 1.0, -1.0]), np.array([1.0, 2.0, 0.5])
    ours, _ = causal_normalize(features, CONFIG, prior_mean=prior_mean, prior_std=prior_std)
    alpha, prior_weight = forgetting_factor(CONFIG), 100.0  # 1 s of 10 ms frames
    for t in [0, 1, 17, 49]:
        weights = alpha ** (t - np.arange(t + 1))  # frame k weighs α^{t−k}
        prior = prior_weight * alpha ** (t + 1)  # the prior is forgotten like a frame before 0
        total = weights.sum() + prior
        mean = (weights @ features[: t + 1] + prior * prior_mean) / total
        variance = (
            weights @ (features[: t + 1] - mean) ** 2 + prior * (prior_std**2 + (prior_mean - mean) ** 2)
        ) / total
        np.testing.assert_allclose(ours[t], (features[t] - mean) / np.sqrt(variance), rtol=1e-10)


def test_causal_normaliser_in_chunks_equals_one_call():
    features = np.random.default_rng(1).normal(0.0, 1.0, (123, 4))
    prior = dict(prior_mean=np.zeros(4), prior_std=np.ones(4))
    batch, _ = causal_normalize(features, CONFIG, **prior)
    state, pieces = None, []
    for start, stop in [(0, 1), (1, 40), (40, 40), (40, 123)]:
        piece, state = causal_normalize(features[start:stop], CONFIG, state=state, **prior)
        pieces.append(piece)
    np.testing.assert_allclose(np.concatenate(pieces), batch, rtol=1e-12, atol=1e-12)


def test_causal_normaliser_adapts_to_a_new_speaker_within_a_few_seconds():
    # 10 s of a speaker 3 prior stds away: the pooled variance stays inflated for a few time constants
    features = np.random.default_rng(2).normal(3.0, 2.0, (1000, 2))
    out, _ = causal_normalize(features, CONFIG, prior_mean=np.zeros(2), prior_std=np.ones(2))
    late = out[600:]  # after 6 s = 3 time constants
    assert np.all(np.abs(late.mean(axis=0)) < 0.2)
    assert np.all(np.abs(late.std(axis=0) - 1.0) < 0.2)


def test_constant_features_normalise_to_finite_values_decaying_to_zero():
    out, _ = causal_normalize(np.full((2000, 3), 7.0), CONFIG, prior_mean=np.zeros(3), prior_std=np.ones(3))
    assert np.all(np.isfinite(out))
    assert np.all(np.abs(out[-1]) < 0.01)  # decays as α^(t/2): e^-5 after 20 s
    assert np.all(np.abs(out[-1]) < np.abs(out[500]))


def test_causal_normaliser_refuses_features_of_the_wrong_width():
    with pytest.raises(FeatureError, match="featureDimension"):
        causal_normalize(np.zeros((5, 3)), CONFIG, prior_mean=np.zeros(4), prior_std=np.ones(4))


def test_global_normalisation_is_a_z_score_with_a_std_floor():
    features = np.array([[1.0, 5.0], [3.0, 5.0]])
    mean, std = feature_statistics([features])
    np.testing.assert_allclose(mean, [2.0, 5.0])
    np.testing.assert_allclose(std, [1.0, 0.0])
    np.testing.assert_allclose(global_normalize(features, CONFIG, mean=mean, std=std), [[-1.0, 0.0], [1.0, 0.0]])


def test_statistics_of_no_frames_are_refused():
    with pytest.raises(FeatureError, match="no frames"):
        feature_statistics([np.zeros((0, 3))])
