"""Linear prediction: autocorrelation, Levinson–Durbin recursion, LPC cepstra. float64, vectorised over frames.

Convention: the all-pole model is 1/A(z), A(z) = 1 + a1·z⁻¹ + … + ap·z⁻ᵖ, so `a[:, 0] == 1` (librosa.lpc and
scipy's convention). The prediction of x[n] is −Σ_k a_k·x[n−k].
"""

from __future__ import annotations

import numpy as np


def autocorrelation(frames: np.ndarray, max_lag: int) -> np.ndarray:
    """Biased autocorrelation per frame: r[t, k] = Σ_{n=0}^{N−1−k} x[t, n]·x[t, n+k], k = 0..max_lag.

    (frames, N) → (frames, max_lag + 1). Biased (no 1/(N−k)), so the Toeplitz matrix is positive semi-definite
    and Levinson–Durbin gives a stable filter.
    """
    frames = np.asarray(frames, dtype=np.float64)
    length = frames.shape[-1]
    lags = [np.sum(frames[:, : length - k] * frames[:, k:], axis=-1) for k in range(max_lag + 1)]
    return np.stack(lags, axis=-1)


def levinson_durbin(r: np.ndarray, order: int, *, floor: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Solve the normal equations Σ_j a_j·r[|i−j|] = −r[i] (i = 1..p) for each frame by Levinson–Durbin.

    r: (frames, ≥ order+1) autocorrelation. `floor` is added to r[0] first (a white-noise floor) so an all-zero
    frame gives a = [1, 0, …, 0] instead of 0/0. Recursion for i = 1..p, with error E_0 = r[0]:
        k_i = −(r[i] + Σ_{j=1}^{i−1} a_j·r[i−j]) / E_{i−1}
        a_j ← a_j + k_i·a_{i−j} (j = 1..i−1),  a_i = k_i,  E_i = E_{i−1}·(1 − k_i²)
    Returns a (frames, order+1) with a[:, 0] = 1, and the final prediction error E_p (frames,), in r's units.
    """
    r = np.asarray(r, dtype=np.float64).copy()
    r[:, 0] += floor
    frame_total = r.shape[0]
    a = np.zeros((frame_total, order + 1))
    a[:, 0] = 1.0
    error = r[:, 0].copy()  # (frames,)
    for i in range(1, order + 1):
        acc = r[:, i] + np.sum(a[:, 1:i] * r[:, i - 1 : 0 : -1], axis=-1)  # r[i] + Σ_{j=1}^{i−1} a_j r[i−j]
        # error > 0 for any positive-definite r; the guard keeps a degenerate frame finite (k = 0)
        k = np.where(error > 0, -acc / np.where(error > 0, error, 1.0), 0.0)
        a[:, 1:i] = a[:, 1:i] + k[:, None] * a[:, i - 1 : 0 : -1]
        a[:, i] = k
        error = error * (1.0 - k * k)
    return a, error


def lpc_to_cepstrum(a: np.ndarray, count: int) -> np.ndarray:
    """Cepstrum c_1..c_count of the all-pole model 1/A(z) (gain excluded). (frames, p+1) → (frames, count).

        c_n = −a_n − Σ_{k=1}^{n−1} (k/n)·c_k·a_{n−k},   with a_m = 0 for m > p

    (Markel & Gray; the complex cepstrum of the minimum-phase 1/A, i.e. twice the real cepstrum for n ≥ 1.)
    """
    a = np.asarray(a, dtype=np.float64)
    order = a.shape[-1] - 1
    cepstrum = np.zeros((a.shape[0], count + 1))  # column 0 unused (c0 is the gain's log)
    for n in range(1, count + 1):
        total = -a[:, n] if n <= order else np.zeros(a.shape[0])
        for k in range(max(1, n - order), n):
            total = total - (k / n) * cepstrum[:, k] * a[:, n - k]
        cepstrum[:, n] = total
    return cepstrum[:, 1:]


def lpc_cepstra(emphasized_windowed_frames: np.ndarray, *, order: int, count: int, floor: float) -> np.ndarray:
    """LPC cepstra of pre-emphasised, windowed frames: (frames, N) → (frames, count)."""
    r = autocorrelation(emphasized_windowed_frames, order)
    a, _ = levinson_durbin(r, order, floor=floor)
    return lpc_to_cepstrum(a, count)
