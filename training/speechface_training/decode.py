"""Network outputs → FAP frames: the paper's binary-code decoding and the interpolation smoothing.

Decoding (docs/contract.md):
- `direct`: the outputs are already FAP values (B, K) in FAP units.
- `binary_pattern`: `bits` sigmoid outputs (B, bits), most significant first; bit b is 1 when ≥ 0.5; the code is a
  pattern index, clamped to the last pattern when it is ≥ the pattern count; the pattern's centroid (K,) gives the
  FAP values.

Smoothing, our reading of the paper's "插值平滑" (interpolation smoothing, section 3.2: the network's output
sequence jitters because the face has only 29 patterns, so the output sequence is smoothed by interpolation):
1. At the model's frame rate, each decoded frame is replaced by the mean of the `movingAverageFrames` frames
   centred on it (an odd count; indices clamped to the first/last frame, so edges repeat). This removes single-frame
   pattern flicker; it costs (movingAverageFrames − 1)/2 frames of look-ahead, which the sidecar's
   `lookaheadSeconds` includes. `movingAverageFrames = 1` is the identity.
2. Between model frames the face is driven by linear interpolation of consecutive frames at render time (the
   paper's "glue the piecewise-constant pattern segments with linear interpolation"); `interpolate_frames` is the
   reference for that step, the TypeScript face does it per rendered frame.

Sidecar form: `{"kind": "linear_interpolation", "movingAverageFrames": 3}`; `{"kind": "none"}` means 1.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


class DecodeError(ValueError):
    """A decode or smoothing specification that cannot be applied; the message names the field and the fix."""


@dataclass(frozen=True)
class Smoothing:
    moving_average_frames: int = 1  # odd count of model frames averaged around each frame; 1 = none

    def __post_init__(self) -> None:
        if self.moving_average_frames < 1 or self.moving_average_frames % 2 == 0:
            raise DecodeError(
                f"smoothing.movingAverageFrames must be an odd integer ≥ 1, got {self.moving_average_frames}"
            )

    @property
    def lookahead_frames(self) -> int:
        """Model frames after frame n that the smoothed frame n needs."""
        return (self.moving_average_frames - 1) // 2

    def to_json(self) -> dict:
        return {"kind": "linear_interpolation", "movingAverageFrames": self.moving_average_frames}

    @staticmethod
    def from_json(spec: dict) -> Smoothing:
        if spec.get("kind") == "none":  # the sidecar schema's short form of movingAverageFrames = 1
            return Smoothing()
        if spec.get("kind") != "linear_interpolation":
            raise DecodeError(f"smoothing.kind must be 'linear_interpolation' or 'none', got {spec.get('kind')!r}")
        return Smoothing(moving_average_frames=int(spec.get("movingAverageFrames", 1)))


def decode_binary_codes(bit_probabilities: np.ndarray) -> np.ndarray:
    """(N, bits) sigmoid outputs → (N,) int64 code values; bit 0 is the most significant, 1 when ≥ 0.5."""
    bits = (np.asarray(bit_probabilities) >= 0.5).astype(np.int64)  # (N, bits)
    weights = 1 << np.arange(bits.shape[1] - 1, -1, -1, dtype=np.int64)  # (bits,)
    return bits @ weights


def decode_patterns(bit_probabilities: np.ndarray, centroids: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(N, bits) outputs, (P, K) centroids in FAP units → pattern indices (N,) clamped to P − 1, FAP values (N, K)."""
    centroids = np.asarray(centroids, dtype=np.float64)
    if centroids.ndim != 2 or centroids.shape[0] < 1:
        raise DecodeError(f"patterns.centroids must be a non-empty [patterns, faps] array, got {centroids.shape}")
    indices = np.minimum(decode_binary_codes(bit_probabilities), centroids.shape[0] - 1)  # (N,)
    return indices, centroids[indices]


def smooth_frames(values: np.ndarray, smoothing: Smoothing) -> np.ndarray:
    """(N, K) FAP frames → (N, K): centred moving average over `moving_average_frames`, edge frames repeated."""
    values = np.asarray(values, dtype=np.float64)
    half = smoothing.lookahead_frames
    if half == 0 or values.shape[0] == 0:
        return values.copy()
    n = values.shape[0]
    offsets = np.arange(-half, half + 1)  # (W,)
    indices = np.clip(np.arange(n)[:, None] + offsets[None, :], 0, n - 1)  # (N, W)
    return values[indices].mean(axis=1)


def interpolate_frames(frame_times_s: np.ndarray, values: np.ndarray, query_times_s: np.ndarray) -> np.ndarray:
    """Linear interpolation of (N, K) frames at (N,) times in seconds to (M,) query times → (M, K).

    Queries before the first or after the last frame hold the edge frame (no extrapolation).
    """
    values = np.asarray(values, dtype=np.float64)
    if values.shape[0] == 0:
        raise DecodeError("cannot interpolate an empty FAP track: give at least one frame")
    return np.stack(
        [np.interp(query_times_s, frame_times_s, values[:, k]) for k in range(values.shape[1])], axis=1
    ).reshape(len(query_times_s), values.shape[1])
