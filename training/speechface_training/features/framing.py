"""Framing, pre-emphasis and the analysis window. All float64.

Frame `i` covers samples `[i·hop, i·hop + window)` (docs/contract.md); a signal of N samples has
`max(0, floor((N − window)/hop) + 1)` frames: no padding, a partial last frame is dropped.
"""

from __future__ import annotations

import numpy as np


def frame_count(sample_count: int, window_length: int, hop_length: int) -> int:
    """Number of complete frames in `sample_count` samples: max(0, floor((N − window)/hop) + 1)."""
    if sample_count < window_length:
        return 0
    return (sample_count - window_length) // hop_length + 1


def frame_signal(samples: np.ndarray, window_length: int, hop_length: int) -> np.ndarray:
    """Cut `samples` (N,) into frames (frames, window_length): row i is samples[i·hop : i·hop + window]."""
    samples = np.asarray(samples, dtype=np.float64)
    count = frame_count(samples.shape[0], window_length, hop_length)
    starts = np.arange(count)[:, None] * hop_length  # (frames, 1)
    return samples[starts + np.arange(window_length)[None, :]]  # (frames, window)


def pre_emphasize(samples: np.ndarray, coefficient: float) -> np.ndarray:
    """First-order pre-emphasis over the whole signal: y[n] = x[n] − α·x[n−1], x[−1] = 0. (N,) → (N,).

    Streaming needs one sample of state (the previous input sample, 0 before the first).
    """
    samples = np.asarray(samples, dtype=np.float64)
    emphasized = samples.copy()
    emphasized[1:] -= coefficient * samples[:-1]
    return emphasized


def hamming_window(length: int) -> np.ndarray:
    """Symmetric Hamming window (length,): w[n] = 0.54 − 0.46·cos(2πn/(length − 1)), n = 0..length−1."""
    n = np.arange(length, dtype=np.float64)
    return 0.54 - 0.46 * np.cos(2.0 * np.pi * n / (length - 1))


def frames_with_history(samples: np.ndarray, window_length: int, hop_length: int, history: int) -> np.ndarray:
    """Frames extended `history` samples into the past: (frames, history + window_length).

    Row i is samples[i·hop − history : i·hop + window], with zeros standing in for samples before the signal
    start. Used by the F0 tracker, whose lags reach back before the frame; it never reads past the frame end.
    """
    samples = np.asarray(samples, dtype=np.float64)
    padded = np.concatenate([np.zeros(history), samples])  # sample n is padded[n + history]
    count = frame_count(samples.shape[0], window_length, hop_length)
    starts = np.arange(count)[:, None] * hop_length  # (frames, 1), index into padded = frame start − history
    return padded[starts + np.arange(history + window_length)[None, :]]
