"""F0 and voicing by YIN (de Cheveigné & Kawahara 2002, steps 1–5; no step 6), causal and frame-local. float64.

For frame t with samples x[s .. s+W−1] (s = t·hop, W = window), lags τ = 0..τmax+1 with τmax = ceil(fs/minHz):
  1. difference:  d(τ) = Σ_{j=s}^{s+W−1} (x[j] − x[j−τ])²      the lags reach BACK before the frame, never past
                  its end, so F0 adds no look-ahead; samples before the signal start are 0
  2. CMND:        d'(0) = 1,  d'(τ) = d(τ)·τ / Σ_{u=1}^{τ} d(u)    (d'(τ) = 1 where that sum is 0: silence)
  3. threshold:   τ* = the first τ in [τmin, τmax] with d'(τ) < threshold, then moved on while d'(τ+1) < d'(τ)
                  (to the bottom of that dip, τ* ≤ τmax); if no τ is below the threshold, τ* = the first argmin of
                  d' over [τmin, τmax]. τmin = max(2, floor(fs/maxHz)).
  4. parabola:    δ = ½·(d'(τ*−1) − d'(τ*+1)) / (d'(τ*−1) − 2d'(τ*) + d'(τ*+1)) when that denominator > 0, else 0;
                  δ clipped to [−½, ½];  F0 = fs / (τ* + δ) Hz
  5. voicing:     voiced ⇔ d'(τ*) < threshold and frame energy ≥ minEnergyDb;  periodicity = clip(1 − d'(τ*), 0, 1)
The raw samples are used (no window, no pre-emphasis); d is invariant to a DC offset. Because the lags look
back, the F0 of frame t describes samples [s − τ*, s + W): its centre lies half a period (τ*/2, about 4 ms at
125 Hz) before the frame centre, a fixed, causal offset that the network's context absorbs.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from speechface_training.features.config import PitchConfig


@dataclass(frozen=True)
class PitchTrack:
    """Per-frame YIN output; every array (frames,)."""

    f0_hz: np.ndarray  # F0 estimate, Hz (also on unvoiced frames: the best candidate; use `voiced`)
    voiced: np.ndarray  # bool voicing decision
    periodicity: np.ndarray  # clip(1 − d'(τ*), 0, 1): near 1 for clean periodic frames


def yin_difference(history_frames: np.ndarray, *, window_length: int, max_lag: int) -> np.ndarray:
    """Step 1: d(τ), τ = 0..max_lag+1. history_frames (frames, H + W) with H = max_lag + 1 → (frames, max_lag + 2).

    history_frames[:, H + j] is frame sample j; history_frames[:, H + j − τ] is τ samples earlier.
    """
    history = history_frames.shape[-1] - window_length
    current = history_frames[:, history:]  # (frames, W)
    differences = np.zeros((history_frames.shape[0], max_lag + 2))
    for lag in range(1, max_lag + 2):
        lagged = history_frames[:, history - lag : history - lag + window_length]  # (frames, W)
        differences[:, lag] = np.sum((current - lagged) ** 2, axis=-1)
    return differences


def cumulative_mean_normalized(differences: np.ndarray) -> np.ndarray:
    """Step 2: d'(τ) from d(τ), (frames, lags) → (frames, lags); d'(0) = 1 and d' = 1 where Σ_{u≤τ} d(u) = 0."""
    lags = np.arange(differences.shape[-1], dtype=np.float64)
    cumulative = np.cumsum(differences, axis=-1)  # Σ_{u=0}^{τ} d(u) (d(0) = 0)
    safe = np.where(cumulative > 0, cumulative, 1.0)
    normalized = np.where(cumulative > 0, differences * lags / safe, 1.0)
    normalized[:, 0] = 1.0
    return normalized


def yin_pick(normalized: np.ndarray, *, min_lag: int, max_lag: int, threshold: float) -> tuple[np.ndarray, np.ndarray]:
    """Steps 3–4: chosen lag τ* (frames,) int and refined lag τ* + δ (frames,) float, samples."""
    frame_total = normalized.shape[0]
    search = normalized[:, min_lag : max_lag + 1]  # (frames, L), column i is τ = min_lag + i
    below = search < threshold
    has_dip = below.any(axis=-1)
    first_below = np.argmax(below, axis=-1)  # index of the first τ under the threshold
    # stop at the first τ ≥ first_below where d' no longer falls (or at τmax)
    stops = normalized[:, min_lag + 1 : max_lag + 2] >= search  # d'(τ+1) ≥ d'(τ), (frames, L)
    stops[:, -1] = True
    columns = np.arange(search.shape[-1])[None, :]
    dip_bottom = np.argmax(stops & (columns >= first_below[:, None]), axis=-1)
    chosen = np.where(has_dip, dip_bottom, np.argmin(search, axis=-1)) + min_lag  # (frames,)
    rows = np.arange(frame_total)
    before, centre, after = normalized[rows, chosen - 1], normalized[rows, chosen], normalized[rows, chosen + 1]
    curvature = before - 2.0 * centre + after
    shift = np.where(curvature > 0, 0.5 * (before - after) / np.where(curvature > 0, curvature, 1.0), 0.0)
    return chosen, chosen + np.clip(shift, -0.5, 0.5)


def yin_track(
    history_frames: np.ndarray,
    energy_db: np.ndarray,
    config: PitchConfig,
    *,
    sample_rate_hz: float,
    window_length: int,
    min_lag: int,
    max_lag: int,
) -> PitchTrack:
    """YIN over frames with history (frames, max_lag + 1 + W) and their energy (frames,) dBFS → `PitchTrack`."""
    differences = yin_difference(history_frames, window_length=window_length, max_lag=max_lag)
    normalized = cumulative_mean_normalized(differences)
    chosen, refined = yin_pick(normalized, min_lag=min_lag, max_lag=max_lag, threshold=config.threshold)
    best = normalized[np.arange(normalized.shape[0]), chosen]
    voiced = (best < config.threshold) & (energy_db >= config.minEnergyDb)
    return PitchTrack(f0_hz=sample_rate_hz / refined, voiced=voiced, periodicity=np.clip(1.0 - best, 0.0, 1.0))


def f0_feature(track: PitchTrack, config: PitchConfig) -> np.ndarray:
    """The network's F0 input (frames,): log2(F0 / referenceHz) (octaves) when voiced, unvoicedValue otherwise."""
    return np.where(track.voiced, np.log2(track.f0_hz / config.referenceHz), config.unvoicedValue)
