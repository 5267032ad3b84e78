"""Power spectrum of windowed frames. float64, numpy's FFT (an exact DFT up to rounding)."""

from __future__ import annotations

import numpy as np


def power_spectrum(windowed_frames: np.ndarray, fft_size: int, window: np.ndarray) -> np.ndarray:
    """Power spectrum per frame, normalised by the window energy. (frames, window) → (frames, fft_size//2 + 1).

        P[t, k] = |Σ_n x_w[t, n]·e^{−2πi·k·n/fft_size}|² / Σ_n w[n]²,   k = 0..fft_size/2

    The frame is zero-padded at its end to `fft_size`. With this scale, white noise of variance σ² has
    E[P[k]] = σ² in every bin, so the power floors are absolute levels (1e-10 is −100 dB below a full-scale noise).
    Bin k is at k·fs/fft_size Hz.
    """
    spectrum = np.fft.rfft(windowed_frames, n=fft_size, axis=-1)  # (frames, fft_size//2 + 1), complex
    return (spectrum.real**2 + spectrum.imag**2) / float(np.sum(window**2))


def bin_frequencies_hz(fft_size: int, sample_rate_hz: float) -> np.ndarray:
    """Centre frequency of each power-spectrum bin, Hz: (fft_size//2 + 1,) = k·fs/fft_size."""
    return np.arange(fft_size // 2 + 1, dtype=np.float64) * sample_rate_hz / fft_size
