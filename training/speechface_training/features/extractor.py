"""The per-preset feature extractor: samples → (frames, featureDimension) raw features. float64 throughout.

Pipeline per frame (frame i = samples [i·hop, i·hop + window), docs/contract.md), in feature order:
  lpcc    pre-emphasis (whole signal) → frame → Hamming → autocorrelation → Levinson–Durbin → cepstra  (lpc.py)
  logmel  pre-emphasis → frame → Hamming → power spectrum → mel triangles → dB                       (mel.py)
  rplp    frame → Hamming → power spectrum → Bark bands → ln → RASTA → loudness → ^0.33 → LPC → cepstra (rasta_plp.py)
  f0      frame + history of ceil(fs/minHz)+1 earlier samples → YIN → log2(F0/ref) or 0               (pitch.py)
  voicing YIN periodicity                                                                             (pitch.py)
  energy  frame → 10·log10(mean square) dBFS                                                          (energy.py)
"""

from __future__ import annotations

import numpy as np

from speechface_training.features.config import (
    FeatureConfig,
    feature_dimension,
    max_yin_lag,
    min_yin_lag,
    pitch_history_samples,
    validate_config,
)
from speechface_training.features.energy import log_energy_db
from speechface_training.features.errors import FeatureError
from speechface_training.features.framing import frame_signal, frames_with_history, hamming_window, pre_emphasize
from speechface_training.features.lpc import lpc_cepstra
from speechface_training.features.mel import log_mel_db
from speechface_training.features.pitch import PitchTrack, f0_feature, yin_track
from speechface_training.features.rasta_plp import rasta_plp_cepstra
from speechface_training.features.resample import resample_to_rate
from speechface_training.features.spectrum import power_spectrum

# Float audio may overshoot full scale by a hair after decoding; more than this is a wrong scale, not a nuance.
MAX_ABS_SAMPLE = 1.001


def check_samples(samples: np.ndarray, sample_rate_hz: float) -> np.ndarray:
    """Validate mono audio in [−1, 1] and return it as float64 (N,); raise `FeatureError` naming the problem."""
    array = np.asarray(samples)
    if array.ndim != 1:
        raise FeatureError(
            "INVALID_SAMPLE_TYPE", f"samples must be mono (N,), got shape {array.shape}: mix channels down first"
        )
    if not np.issubdtype(array.dtype, np.floating):
        raise FeatureError(
            "INVALID_SAMPLE_TYPE",
            f"samples must be float in [-1, 1], got {array.dtype}: "
            "divide integer PCM by its full scale (16-bit: 32768)",
        )
    array = array.astype(np.float64)
    if not np.all(np.isfinite(array)):
        bad = int(np.flatnonzero(~np.isfinite(array))[0])
        raise FeatureError("NON_FINITE_SAMPLES", f"sample {bad} is {array[bad]}: remove NaN/inf from the audio")
    peak = float(np.max(np.abs(array))) if array.size else 0.0
    if peak > MAX_ABS_SAMPLE:
        raise FeatureError(
            "SAMPLES_OUT_OF_RANGE",
            f"peak |sample| is {peak:.4g}, outside [-1, 1]: scale the audio (16-bit PCM: divide by 32768)",
        )
    if not (np.isfinite(sample_rate_hz) and sample_rate_hz > 0):
        raise FeatureError(
            "UNSUPPORTED_SAMPLE_RATE", f"the sample rate must be a positive number of Hz, got {sample_rate_hz}"
        )
    return array


def extract_features(samples: np.ndarray, sample_rate_hz: float, config: FeatureConfig) -> np.ndarray:
    """Raw features of mono audio: (N,) float in [−1, 1] at `sample_rate_hz` → (frames, featureDimension) float64.

    Resamples to `config.sampleRateHz` first when the rates differ (`resample.py`). frames =
    max(0, floor((N' − window)/hop) + 1) for the N' samples at the preset rate; a shorter signal gives (0, dim).
    """
    validate_config(config)
    array = check_samples(samples, sample_rate_hz)
    if sample_rate_hz != config.sampleRateHz:
        array = resample_to_rate(array, sample_rate_hz, config.sampleRateHz)
    return extract_features_at_rate(array, config)


def track_pitch(samples: np.ndarray, energy_db: np.ndarray, config: FeatureConfig) -> PitchTrack:
    """YIN over every frame of samples (N,) at the preset rate, given their energy (frames,) dBFS → `PitchTrack`."""
    window_length, hop = config.windowLengthSamples, config.hopLengthSamples
    return yin_track(
        frames_with_history(samples, window_length, hop, pitch_history_samples(config)),
        energy_db,
        config.pitch,
        sample_rate_hz=config.sampleRateHz,
        window_length=window_length,
        min_lag=min_yin_lag(config),
        max_lag=max_yin_lag(config),
    )


def extract_features_at_rate(samples: np.ndarray, config: FeatureConfig) -> np.ndarray:
    """`extract_features` for samples already at `config.sampleRateHz`: (N,) → (frames, featureDimension)."""
    x = np.asarray(samples, dtype=np.float64)
    window_length, hop = config.windowLengthSamples, config.hopLengthSamples
    window = hamming_window(window_length)
    raw_frames = frame_signal(x, window_length, hop)  # (frames, window)
    if raw_frames.shape[0] == 0:
        return np.zeros((0, feature_dimension(config)))
    energy_db = log_energy_db(raw_frames, floor_db=config.energy.floorDb)  # (frames,)
    blocks: list[np.ndarray] = []
    if config.lpc is not None or config.mel is not None:
        emphasized = frame_signal(pre_emphasize(x, config.preEmphasis), window_length, hop) * window
        if config.lpc is not None:
            lpc = config.lpc
            blocks.append(
                lpc_cepstra(emphasized, order=lpc.order, count=lpc.cepstrumCount, floor=lpc.autocorrelationFloor)
            )
        if config.mel is not None:
            power = power_spectrum(emphasized, config.fftSize, window)
            blocks.append(log_mel_db(power, config.mel, fft_size=config.fftSize, sample_rate_hz=config.sampleRateHz))
    if config.rastaPlp is not None:
        power = power_spectrum(raw_frames * window, config.fftSize, window)
        cepstra, _ = rasta_plp_cepstra(
            power, config.rastaPlp, fft_size=config.fftSize, sample_rate_hz=config.sampleRateHz
        )
        blocks.append(cepstra)
    track = track_pitch(x, energy_db, config)
    blocks.append(f0_feature(track, config.pitch)[:, None])
    if config.pitch.includeVoicing:
        blocks.append(track.periodicity[:, None])
    blocks.append(energy_db[:, None])
    features = np.concatenate(blocks, axis=1)  # (frames, dim)
    if not np.all(np.isfinite(features)):  # a bug, never an input problem: fail loudly rather than feed NaN on
        raise FeatureError("NON_FINITE_FEATURES", "non-finite feature produced; please report with the audio")
    return features
