"""Baselines every model must beat, fitted on the train clips only.

- `MeanFace`: every frame is the mean of the train frames, per FAP (what a face that ignores the audio scores).
- `EnergyJaw`: the paper's cue without learning: each FAP is linear in the frame's log energy,
  fap_k(t) = a_k + b_k * log10(energy(t)), a_k and b_k least squares over the train frames. The jaw and lips open
  with loudness; FAPs that do not follow it get b_k near 0. Energy: mean square of the audio in a 40 ms window
  centred on t (centred, so the baseline has 20 ms of look-ahead), floored at 1e-10 (digital silence).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

ENERGY_WINDOW_S = 0.040  # analysis window of the energy baseline, seconds
ENERGY_FLOOR = 1e-10  # mean-square floor (about -100 dB re full scale)


class BaselineError(ValueError):
    """A baseline that cannot be fitted or applied; the message says why and what to do."""


def frame_log_energy(samples: np.ndarray, sample_rate_hz: float, times_s: np.ndarray) -> np.ndarray:
    """log10 mean-square energy (T,) of (N,) audio in a 40 ms window centred on each time in `times_s` (T,)."""
    samples = np.asarray(samples, dtype=np.float64)
    if samples.ndim != 1:
        raise BaselineError(f"audio must be mono (N,), got shape {samples.shape}")
    half = max(1, int(round(ENERGY_WINDOW_S * sample_rate_hz / 2)))
    squares = np.concatenate([[0.0], np.cumsum(samples * samples)])  # (N + 1,) prefix sums
    centres = np.round(np.asarray(times_s, dtype=np.float64) * sample_rate_hz).astype(np.int64)
    starts = np.clip(centres - half, 0, len(samples))
    ends = np.clip(centres + half, 0, len(samples))
    lengths = np.maximum(ends - starts, 1)
    mean_square = (squares[ends] - squares[starts]) / lengths
    return np.log10(np.maximum(mean_square, ENERGY_FLOOR))


@dataclass(frozen=True)
class MeanFace:
    fap_ids: tuple[int, ...]
    mean: np.ndarray  # (F,) FAP units

    name = "mean face"

    @staticmethod
    def fit(fap_ids: Sequence[int], train_frames: np.ndarray) -> MeanFace:
        """train_frames (N, F) valid frames in FAP units."""
        if len(train_frames) == 0:
            raise BaselineError("no valid train frames to fit the mean face: check the train split")
        return MeanFace(tuple(int(f) for f in fap_ids), np.asarray(train_frames, dtype=np.float64).mean(axis=0))

    def predict(self, log_energy: np.ndarray) -> np.ndarray:
        """(T,) log energies (ignored) -> (T, F) FAP units."""
        return np.tile(self.mean, (len(log_energy), 1))


@dataclass(frozen=True)
class EnergyJaw:
    fap_ids: tuple[int, ...]
    intercept: np.ndarray  # (F,) FAP units
    slope: np.ndarray  # (F,) FAP units per decade of energy

    name = "energy jaw"

    @staticmethod
    def fit(fap_ids: Sequence[int], train_frames: np.ndarray, log_energy: np.ndarray) -> EnergyJaw:
        """Least squares on train_frames (N, F) valid frames and their log energies (N,)."""
        train_frames = np.asarray(train_frames, dtype=np.float64)
        log_energy = np.asarray(log_energy, dtype=np.float64)
        if len(train_frames) < 2 or len(train_frames) != len(log_energy):
            raise BaselineError(
                f"the energy baseline needs >= 2 train frames with one energy each, got {len(train_frames)} "
                f"frames and {len(log_energy)} energies"
            )
        if np.ptp(log_energy) == 0:
            raise BaselineError("the train audio has constant energy (silent?): the energy baseline cannot be fitted")
        design = np.stack([np.ones_like(log_energy), log_energy], axis=1)  # (N, 2)
        coefficients, *_ = np.linalg.lstsq(design, train_frames, rcond=None)  # (2, F)
        return EnergyJaw(tuple(int(f) for f in fap_ids), coefficients[0], coefficients[1])

    def predict(self, log_energy: np.ndarray) -> np.ndarray:
        """(T,) log10 energies -> (T, F) FAP units."""
        return self.intercept[None, :] + np.asarray(log_energy, dtype=np.float64)[:, None] * self.slope[None, :]
