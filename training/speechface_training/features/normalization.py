"""Feature normalisation before the network: causal running statistics (`default`) or a global z-score (`paper`).

Causal (per utterance, streaming-exact): exponentially weighted mean and variance, updated with the current
frame BEFORE normalising it, started from a prior (the sidecar's `normalization.mean`/`std`, the training-set
statistics) that counts as `priorWeightSeconds` of audio and is forgotten like any old frame. Per frame t, per
feature (α = exp(−hop / (fs·timeConstantSeconds)), W_0 = priorWeightSeconds·fs/hop, m_0 = prior mean,
S_0 = prior std²·W_0):
    W_t = α·W_{t−1} + 1
    δ   = x_t − m_{t−1}
    m_t = m_{t−1} + δ / W_t
    S_t = α·S_{t−1} + δ·(x_t − m_t)          (West 1979: the weighted scatter Σ_k α^{t−k}·(x_k − m_t)², exact)
    y_t = (x_t − m_t) / max(sqrt(S_t / W_t), stdFloor)
With time constant 2 s the statistics are those of the last few seconds: the speaker's level and pitch register
and the microphone's colouring are removed within a sentence, while a pause of silence does not erase them.
The variance is pooled with the prior's, so a speaker far from the prior (k prior stds away) reads as extra
variance until the prior is forgotten (its weight falls as α^t: 5 % after 3 time constants).

Global: y_t = (x_t − mean) / max(std, stdFloor).
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

from speechface_training.features.config import FeatureConfig
from speechface_training.features.errors import FeatureError


@dataclass(frozen=True)
class CausalNormalizerState:
    """Running statistics after some frames; every array (dim,)."""

    weight: float  # W_t: effective number of frames behind the statistics (prior included)
    mean: np.ndarray  # m_t, feature units
    scatter: np.ndarray  # S_t, feature units² × frames


def forgetting_factor(config: FeatureConfig) -> float:
    """α = exp(−hop / (fs·timeConstantSeconds)): the weight a frame keeps after one hop."""
    hop_seconds = config.hopLengthSamples / config.sampleRateHz
    return math.exp(-hop_seconds / config.normalization.timeConstantSeconds)


def initial_normalizer_state(
    config: FeatureConfig, *, prior_mean: np.ndarray, prior_std: np.ndarray
) -> CausalNormalizerState:
    """The state before the first frame: the prior counted as W_0 = priorWeightSeconds·fs/hop frames."""
    prior_mean = _check_statistic(prior_mean, "prior_mean")
    prior_std = _check_statistic(prior_std, "prior_std")
    if prior_mean.shape != prior_std.shape:
        raise FeatureError("INVALID_NORMALIZATION", "prior_mean and prior_std must have the same length")
    weight = config.normalization.priorWeightSeconds * config.sampleRateHz / config.hopLengthSamples
    return CausalNormalizerState(weight=weight, mean=prior_mean.copy(), scatter=prior_std**2 * weight)


def causal_normalize(
    features: np.ndarray,
    config: FeatureConfig,
    *,
    prior_mean: np.ndarray,
    prior_std: np.ndarray,
    state: CausalNormalizerState | None = None,
) -> tuple[np.ndarray, CausalNormalizerState]:
    """Normalise (frames, dim) features causally → ((frames, dim), state after the last frame).

    `state=None` starts from the prior. Feeding consecutive chunks with the returned state gives exactly the
    one-call result. A pure function: the inputs are not modified.
    """
    features = np.asarray(features, dtype=np.float64)
    if state is None:
        state = initial_normalizer_state(config, prior_mean=prior_mean, prior_std=prior_std)
    if features.ndim != 2 or features.shape[1] != state.mean.shape[0]:
        raise FeatureError(
            "INVALID_NORMALIZATION",
            f"features must be (frames, {state.mean.shape[0]}), got {features.shape}: check featureDimension",
        )
    alpha = forgetting_factor(config)
    floor = config.normalization.stdFloor
    weight, mean, scatter = state.weight, state.mean.copy(), state.scatter.copy()
    output = np.empty_like(features)
    for t in range(features.shape[0]):
        x = features[t]
        weight = alpha * weight + 1.0
        delta = x - mean
        mean = mean + delta / weight
        scatter = alpha * scatter + delta * (x - mean)
        output[t] = (x - mean) / np.maximum(np.sqrt(np.maximum(scatter, 0.0) / weight), floor)
    return output, CausalNormalizerState(weight=weight, mean=mean, scatter=scatter)


def global_normalize(features: np.ndarray, config: FeatureConfig, *, mean: np.ndarray, std: np.ndarray) -> np.ndarray:
    """(frames, dim) → (frames, dim): (x − mean) / max(std, stdFloor)."""
    mean = _check_statistic(mean, "mean")
    std = _check_statistic(std, "std")
    return (np.asarray(features, dtype=np.float64) - mean) / np.maximum(std, config.normalization.stdFloor)


def feature_statistics(feature_arrays: Iterable[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """Mean and (population) std over all frames of all arrays (each (frames, dim)) → ((dim,), (dim,)).

    These are the sidecar's `normalization.mean` / `std`: the global z-score (`paper`) or the causal prior
    (`default`). Computed in float64 with a two-pass formula.
    """
    stacked = [np.asarray(a, dtype=np.float64) for a in feature_arrays]
    stacked = [a for a in stacked if a.shape[0] > 0]
    if not stacked:
        raise FeatureError("INVALID_NORMALIZATION", "no frames to compute statistics from: pass non-empty features")
    frames = np.concatenate(stacked, axis=0)  # (total frames, dim)
    mean = frames.mean(axis=0)
    return mean, np.sqrt(np.mean((frames - mean) ** 2, axis=0))


def _check_statistic(values: np.ndarray, name: str) -> np.ndarray:
    values = np.asarray(values, dtype=np.float64)
    if values.ndim != 1 or not np.all(np.isfinite(values)):
        raise FeatureError("INVALID_NORMALIZATION", f"{name} must be a finite 1-D array (dim,), got {values.shape}")
    return values
