"""Log mel band energies (HTK mel scale, triangular filters without area normalisation). float64."""

from __future__ import annotations

import numpy as np

from speechface_training.features.config import MelConfig
from speechface_training.features.spectrum import bin_frequencies_hz


def hz_to_mel(frequency_hz: np.ndarray | float) -> np.ndarray:
    """HTK mel: m = 2595·log10(1 + f/700), Hz → mel."""
    return 2595.0 * np.log10(1.0 + np.asarray(frequency_hz, dtype=np.float64) / 700.0)


def mel_to_hz(mel: np.ndarray | float) -> np.ndarray:
    """Inverse HTK mel: f = 700·(10^(m/2595) − 1), mel → Hz."""
    return 700.0 * (10.0 ** (np.asarray(mel, dtype=np.float64) / 2595.0) - 1.0)


def mel_filterbank(config: MelConfig, *, fft_size: int, sample_rate_hz: float) -> np.ndarray:
    """Triangular weights (bands, fft_size//2 + 1), peak 1 (librosa.filters.mel(htk=True, norm=None)).

    Edges e_0..e_{B+1} equally spaced in mel from lowHz to highHz (converted back to Hz); band b rises linearly
    from e_b to e_{b+1} and falls to e_{b+2}:  W[b, k] = max(0, min((f_k − e_b)/(e_{b+1} − e_b),
    (e_{b+2} − f_k)/(e_{b+2} − e_{b+1}))), f_k = k·fs/fft_size.
    """
    edges_hz = mel_to_hz(np.linspace(hz_to_mel(config.lowHz), hz_to_mel(config.highHz), config.bandCount + 2))
    bins_hz = bin_frequencies_hz(fft_size, sample_rate_hz)  # (bins,)
    lower, centre, upper = edges_hz[:-2, None], edges_hz[1:-1, None], edges_hz[2:, None]  # (bands, 1)
    rising = (bins_hz[None, :] - lower) / (centre - lower)
    falling = (upper - bins_hz[None, :]) / (upper - centre)
    return np.maximum(0.0, np.minimum(rising, falling))


def log_mel_db(power: np.ndarray, config: MelConfig, *, fft_size: int, sample_rate_hz: float) -> np.ndarray:
    """Log mel band power, dB: (frames, bins) → (frames, bands). M[t, b] = 10·log10(max(Σ_k W[b,k]·P[t,k], floor)).

    `power` is `spectrum.power_spectrum` of the pre-emphasised, Hamming-windowed frames.
    """
    band_power = power @ mel_filterbank(config, fft_size=fft_size, sample_rate_hz=sample_rate_hz).T
    return 10.0 * np.log10(np.maximum(band_power, config.powerFloor))
