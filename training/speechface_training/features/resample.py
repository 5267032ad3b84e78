"""Resampling for training: polyphase with scipy's Kaiser-windowed FIR (`scipy.signal.resample_poly`).

The runtime (src/audio/) has its own resampler; golden vectors therefore store the samples at the preset's rate,
so that feature parity is tested apart from resampling.
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np
from scipy.signal import resample_poly

from speechface_training.features.errors import FeatureError


def resample_to_rate(samples: np.ndarray, from_hz: float, to_hz: float) -> np.ndarray:
    """Resample mono (N,) float samples from `from_hz` to `to_hz` → (≈ N·to/from,) float64.

    The ratio is taken exactly for integer rates (8040/44100 = 134/735) and to 1 part in 10⁶ otherwise.
    """
    if not (np.isfinite(from_hz) and np.isfinite(to_hz) and from_hz > 0 and to_hz > 0):
        raise FeatureError("UNSUPPORTED_SAMPLE_RATE", f"sample rates must be positive Hz, got {from_hz} → {to_hz}")
    samples = np.asarray(samples, dtype=np.float64)
    if from_hz == to_hz:
        return samples.copy()
    ratio = Fraction(str(float(to_hz))) / Fraction(str(float(from_hz)))
    ratio = ratio.limit_denominator(1_000_000)
    return resample_poly(samples, ratio.numerator, ratio.denominator)
