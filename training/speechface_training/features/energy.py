"""Frame log energy in dBFS."""

from __future__ import annotations

import numpy as np


def log_energy_db(frames: np.ndarray, *, floor_db: float) -> np.ndarray:
    """Log energy of raw (unwindowed, not pre-emphasised) frames: (frames, N) → (frames,), dBFS.

        E[t] = 10·log10(max(mean_n x[t, n]², 10^(floor_db/10)))

    A sine of amplitude A over whole periods gives 20·log10(A) − 3.01 dB; digital silence gives `floor_db`.
    """
    mean_square = np.mean(np.asarray(frames, dtype=np.float64) ** 2, axis=-1)
    return 10.0 * np.log10(np.maximum(mean_square, 10.0 ** (floor_db / 10.0)))
