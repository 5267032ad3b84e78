"""Error measures shared by `cluster` (the paper's Table 1) and `evaluate` (its Table 2 and ours).

Equation (1) of the paper: ErrorSquare(X, Y) = sqrt((X - Y)(X - Y)^T) / ||X||, "X the true data matrix, Y the
true data mapped to its classes, ||X|| the matrix size". Our reading, used for both tables:
- (X - Y)(X - Y)^T of a (frames, FAPs) matrix is read as its trace, the sum of squared residuals, so the numerator
  is the Frobenius norm of the residual ||X - Y||_F (a matrix square root of a frames x frames matrix would not
  give one number);
- ||X|| is read as the Frobenius norm of X, so the error is relative and dimensionless: 0 is perfect, 1 is what
  predicting the neutral face (all FAPs 0) scores. It does not depend on the number of frames or on the FAPU.
The paper's figures (2.9-4.8 in Table 1, 1.2-3.3 in Table 2) are above 1, so its normalisation must differ (it
likely divided by a count, in units we cannot recover); compare our rows with each other, not with its values.
Alongside it we report `rms_frame_error_fap`, sqrt(mean over frames of |x_t - y_t|^2), in FAP units.
"""

from __future__ import annotations

import numpy as np


class MetricError(ValueError):
    """Inputs to a metric that do not fit; the message says which and how."""


def _check_pair(truth: np.ndarray, estimate: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    truth = np.asarray(truth, dtype=np.float64)
    estimate = np.asarray(estimate, dtype=np.float64)
    if truth.shape != estimate.shape:
        raise MetricError(f"truth {truth.shape} and estimate {estimate.shape} must have the same shape")
    if truth.size == 0:
        raise MetricError("no frames to compare: every frame was invalid or the clips are empty")
    if not (np.all(np.isfinite(truth)) and np.all(np.isfinite(estimate))):
        raise MetricError("truth or estimate has NaN/inf values: compare valid frames only")
    return truth, estimate


def error_square(truth: np.ndarray, estimate: np.ndarray) -> float:
    """Equation (1): ||X - Y||_F / ||X||_F for X = truth, Y = estimate, both (frames, FAPs) in FAP units."""
    truth, estimate = _check_pair(truth, estimate)
    norm = float(np.linalg.norm(truth))
    if norm == 0:
        raise MetricError("the true data is all zeros (a neutral face throughout): equation (1) is undefined")
    return float(np.linalg.norm(truth - estimate) / norm)


def rms_frame_error(truth: np.ndarray, estimate: np.ndarray) -> float:
    """sqrt(mean over frames of |x_t - y_t|^2) in FAP units; truth, estimate (frames, FAPs)."""
    truth, estimate = _check_pair(truth, estimate)
    residual = (truth - estimate).reshape(truth.shape[0], -1)
    return float(np.sqrt(np.mean(np.sum(residual * residual, axis=1))))


def rmse_per_column(truth: np.ndarray, estimate: np.ndarray) -> np.ndarray:
    """Root mean square error of each column (FAP), (FAPs,) in the input units; truth, estimate (frames, FAPs)."""
    truth, estimate = _check_pair(truth, estimate)
    return np.sqrt(np.mean((truth - estimate) ** 2, axis=0))


def _is_constant(track: np.ndarray) -> bool:
    """True when a (frames,) track varies by no more than float rounding of its values."""
    return bool(np.ptp(track) <= 1e-9 * (1.0 + float(np.max(np.abs(track)))))


def pearson_r(a: np.ndarray, b: np.ndarray) -> float | None:
    """Pearson correlation of two (frames,) tracks; None when either is constant (r is undefined then)."""
    a, b = _check_pair(a, b)
    if _is_constant(a) or _is_constant(b):
        return None
    a = a - a.mean()
    b = b - b.mean()
    denominator = float(np.sqrt(np.sum(a * a) * np.sum(b * b)))
    return float(np.clip(np.sum(a * b) / denominator, -1.0, 1.0))


def lagged_correlation(
    reference: np.ndarray, follower: np.ndarray, *, max_lag_frames: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Sums for the Pearson r of follower[t] with reference[t - lag], lag = -max..max frames.

    Returns lags (L,), the covariance sums (L,) and the normaliser sqrt(var sums) (L,) over the overlapping
    frames, so that several clips can be pooled by adding their sums. Both tracks are (frames,).
    """
    reference, follower = _check_pair(reference, follower)
    if max_lag_frames < 0:
        raise MetricError(f"max_lag_frames must be >= 0, got {max_lag_frames}")
    lags = np.arange(-max_lag_frames, max_lag_frames + 1)
    covariances = np.zeros(len(lags))
    normalisers = np.zeros(len(lags))
    frames = len(reference)
    for index, lag in enumerate(lags):
        if abs(lag) >= frames - 1:
            continue
        if lag >= 0:
            r, f = reference[: frames - lag], follower[lag:]
        else:
            r, f = reference[-lag:], follower[: frames + lag]
        if _is_constant(r) or _is_constant(f):
            continue  # no correlation is defined at this lag
        r = r - r.mean()
        f = f - f.mean()
        covariances[index] = float(np.sum(r * f))
        normalisers[index] = float(np.sqrt(np.sum(r * r) * np.sum(f * f)))
    return lags, covariances, normalisers


def best_lag(lags: np.ndarray, covariances: np.ndarray, normalisers: np.ndarray) -> int | None:
    """The lag (frames) of the highest pooled correlation; positive = the follower lags the reference.

    None when no lag has a defined correlation (a constant track). Ties go to the lag nearest zero.
    """
    defined = normalisers > 0
    if not defined.any():
        return None
    correlation = np.full(len(lags), -np.inf)
    correlation[defined] = covariances[defined] / normalisers[defined]
    best = np.max(correlation)
    candidates = lags[correlation >= best - 1e-12]
    return int(candidates[np.argmin(np.abs(candidates))])


def nearest_pattern(frames: np.ndarray, centroids: np.ndarray) -> np.ndarray:
    """Index of the nearest pattern (Euclidean in FAP units, as `isodata` assigns) of each frame.

    frames (frames, FAPs) and centroids (patterns, FAPs) in FAP units; returns (frames,) int64.
    """
    frames = np.asarray(frames, dtype=np.float64)
    centroids = np.asarray(centroids, dtype=np.float64)
    if frames.ndim != 2 or centroids.ndim != 2 or frames.shape[1] != centroids.shape[1]:
        raise MetricError(f"frames {frames.shape} and centroids {centroids.shape} must share the FAP axis")
    scores = (centroids * centroids).sum(axis=1)[None, :] - 2.0 * frames @ centroids.T  # (frames, patterns)
    return np.argmin(scores, axis=1).astype(np.int64)
