"""The Python reference runtime: sidecar + ONNX model + audio at any rate → FAP frames at the model's rate.

It follows docs/contract.md step by step, and the TypeScript runtime (`src/inference/`) mirrors it:
0. read the sidecar, check it against `sidecar.schema.json` and the checks across its fields (sidecar.py), and
   work from the typed `Sidecar`;
1. resample the mono signal to `features.sampleRateHz` (polyphase, scipy `resample_poly`, features/resample.py);
2. extract the feature frames (B, D) with the sidecar's feature configuration; frame i covers samples
   [i·hop, i·hop + window);
3. normalise them as `normalization` says (`global`: (x − mean)/max(std, stdFloor); `causal`: the features
   package's running normaliser with mean/std as its prior; constants in `features.normalization`);
4. for output frame n at t_n = n / frameRateHz, centre frame c_n = round((t_n·sampleRate − window/2)/hop) (Python's
   round, half to even), window c_n − pastFrames … c_n + futureFrames clamped to [0, frameCount − 1];
5. run the ONNX model on all windows at once, decode (direct or binary_pattern) and smooth (decode.py).

Output frames: every n with t_n < duration (count = ceil(N/sampleRate · frameRateHz − 1e-9) on the resampled
signal), none when the signal is shorter than one analysis window.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np

from speechface_training.decode import decode_patterns, smooth_frames
from speechface_training.sidecar import SIDECAR_FORMAT_VERSION, RuntimeInputError, Sidecar, read_sidecar

__all__ = ["SIDECAR_FORMAT_VERSION", "RuntimeInputError", "Sidecar", "load_sidecar", "predict_faps"]


@dataclass(frozen=True)
class PredictedTrack:
    times_s: np.ndarray  # (N,) output frame times in seconds from the first sample
    fap_ids: np.ndarray  # (K,) int FAP numbers, the columns of `values`
    values: np.ndarray  # (N, K) float64 FAP values in FAP units, after decoding and smoothing
    raw_values: np.ndarray  # (N, K) float64 FAP values before smoothing
    pattern_indices: np.ndarray | None  # (N,) int64 decoded pattern per frame (binary_pattern models only)


@dataclass(frozen=True)
class LoadedModel:
    sidecar: Sidecar
    session: Any  # onnxruntime.InferenceSession


def load_sidecar(sidecar_path: Path | str) -> Sidecar:
    """Read a sidecar and check it against the schema (sidecar.py); raises RuntimeInputError naming the field."""
    return read_sidecar(sidecar_path)


@lru_cache(maxsize=8)
def _load_cached(sidecar_path: str, modified_ns: int) -> LoadedModel:
    import onnxruntime

    del modified_ns  # part of the cache key only: a rewritten model is reloaded
    sidecar = load_sidecar(sidecar_path)
    onnx_path = Path(sidecar_path).parent / sidecar.model_file
    if not onnx_path.is_file():
        raise RuntimeInputError("MODEL_NOT_FOUND", f"the sidecar names {onnx_path}, which does not exist")
    options = onnxruntime.SessionOptions()
    options.intra_op_num_threads = 1
    options.inter_op_num_threads = 1
    session = onnxruntime.InferenceSession(str(onnx_path), options, providers=["CPUExecutionProvider"])
    return LoadedModel(sidecar=sidecar, session=session)


def load_model(sidecar_path: Path | str) -> LoadedModel:
    path = Path(sidecar_path).resolve()
    return _load_cached(str(path), path.stat().st_mtime_ns if path.exists() else 0)


def resample(samples: np.ndarray, from_rate_hz: float, to_rate_hz: float) -> np.ndarray:
    """(N,) float signal at `from_rate_hz` → (M,) float64 at `to_rate_hz`: the features package's polyphase
    resampler (scipy `resample_poly`), so that training and this runtime see identical samples."""
    from speechface_training.features import resample_to_rate

    return resample_to_rate(np.asarray(samples, dtype=np.float64), from_rate_hz, to_rate_hz)


def check_audio(samples: np.ndarray, sample_rate_hz: float) -> np.ndarray:
    """Validate a mono float signal in [-1, 1] with the features' own check (`features.check_samples`), before
    resampling, as the TypeScript runtime does where audio enters; returns it as (N,) float64.
    Raises RuntimeInputError (code UNSUPPORTED_INPUT) naming the problem and the fix."""
    from speechface_training.features import FeatureError
    from speechface_training.features.extractor import check_samples

    try:
        return check_samples(samples, sample_rate_hz)
    except FeatureError as error:
        raise RuntimeInputError("UNSUPPORTED_INPUT", str(error)) from error


def centre_feature_frames(output_count: int, *, frame_rate_hz: float, sample_rate_hz: float, window: int, hop: int):
    """(output_count,) int64 unclamped centre feature frame c_n of each output frame (Python round: half to even)."""
    return np.array(
        [round(((n / frame_rate_hz) * sample_rate_hz - window / 2) / hop) for n in range(output_count)],
        dtype=np.int64,
    )


def output_frame_count(sample_count: int, *, sample_rate_hz: float, frame_rate_hz: float, feature_frames: int) -> int:
    """Output frames with t_n < duration; 0 when the signal has no feature frame."""
    if feature_frames == 0:
        return 0
    return math.ceil(sample_count / sample_rate_hz * frame_rate_hz - 1e-9)


def assemble_windows(normalised: np.ndarray, centres: np.ndarray, *, past_frames: int, future_frames: int):
    """(F, D) normalised frames, (N,) centres → (N, past + 1 + future, D) float32 windows, indices clamped."""
    offsets = np.arange(-past_frames, future_frames + 1)  # (T,)
    indices = np.clip(centres[:, None] + offsets[None, :], 0, normalised.shape[0] - 1)  # (N, T)
    return normalised[indices].astype(np.float32)


def sidecar_features(sidecar: Sidecar, samples: np.ndarray) -> np.ndarray:
    """(N,) samples already at the model's rate → (F, D) raw features, with the sidecar's feature configuration."""
    from speechface_training.features import extract_features_at_rate

    return extract_features_at_rate(samples, sidecar.features)


def normalise(sidecar: Sidecar, features: np.ndarray) -> np.ndarray:
    """(F, D) raw features → (F, D) normalised as `sidecar.normalization` says (constants in features.normalization)."""
    from speechface_training.features import causal_normalize, global_normalize

    spec = sidecar.normalization
    if spec.kind == "global":
        return global_normalize(features, sidecar.features, mean=spec.mean, std=spec.std)
    return causal_normalize(features, sidecar.features, prior_mean=spec.mean, prior_std=spec.std)[0]


def model_windows(sidecar: Sidecar, samples: np.ndarray, sample_rate_hz: float) -> tuple[np.ndarray, np.ndarray]:
    """Audio → (times_s (N,), windows (N, T, D) float32): steps 1-4 of the module docstring."""
    config = sidecar.features
    model_rate_hz = float(config.sampleRateHz)
    window, hop = config.windowLengthSamples, config.hopLengthSamples
    frame_rate_hz = sidecar.output.frame_rate_hz
    signal = resample(check_audio(samples, sample_rate_hz), sample_rate_hz, model_rate_hz)  # (M,)
    raw = sidecar_features(sidecar, signal)  # (F, D)
    count = output_frame_count(
        len(signal), sample_rate_hz=model_rate_hz, frame_rate_hz=frame_rate_hz, feature_frames=raw.shape[0]
    )
    times_s = np.arange(count) / frame_rate_hz  # (N,)
    if count == 0:
        return times_s, np.zeros((0, sidecar.window_frames, sidecar.feature_dimension), dtype=np.float32)
    centres = centre_feature_frames(
        count, frame_rate_hz=frame_rate_hz, sample_rate_hz=model_rate_hz, window=window, hop=hop
    )
    windows = assemble_windows(
        normalise(sidecar, raw), centres, past_frames=sidecar.past_frames, future_frames=sidecar.future_frames
    )
    return times_s, windows


def run_model(model: LoadedModel, windows: np.ndarray, *, batch: int = 4096) -> np.ndarray:
    """(N, T, D) float32 windows → (N, outputs) raw model outputs, in batches."""
    input_name = model.sidecar.input_name
    output_name = model.sidecar.output.name
    outputs = [
        model.session.run([output_name], {input_name: windows[i : i + batch]})[0] for i in range(0, len(windows), batch)
    ]
    width = model.session.get_outputs()[0].shape[-1]
    return np.concatenate(outputs, axis=0) if outputs else np.zeros((0, int(width)), dtype=np.float32)


def decode_outputs(sidecar: Sidecar, outputs: np.ndarray) -> tuple[np.ndarray, np.ndarray | None]:
    """(N, outputs) → (FAP values (N, K) float64 before smoothing, pattern indices (N,) or None)."""
    if sidecar.decode_kind == "direct":
        return outputs.astype(np.float64), None
    if sidecar.patterns is None:  # the schema requires patterns for binary_pattern; kept for a clear error
        raise RuntimeInputError("MODEL_INCOMPATIBLE", f"{sidecar.name}: a binary_pattern model needs `patterns`")
    indices, values = decode_patterns(outputs, sidecar.patterns.centroids)
    return values, indices


def predict_faps(sidecar_path: Path | str, samples: np.ndarray, sample_rate_hz: float) -> PredictedTrack:
    """Mono audio (N,) at any rate → FAP frames at the model's output rate, exactly per docs/contract.md."""
    model = load_model(sidecar_path)
    sidecar = model.sidecar
    times_s, windows = model_windows(sidecar, samples, sample_rate_hz)
    outputs = run_model(model, windows)
    raw_values, pattern_indices = decode_outputs(sidecar, outputs)
    values = smooth_frames(raw_values, sidecar.smoothing)
    if not np.all(np.isfinite(values)):
        raise RuntimeInputError("MODEL_OUTPUT_INVALID", "the model produced non-finite FAPs: the model file is broken")
    return PredictedTrack(
        times_s=times_s,
        fap_ids=np.asarray(sidecar.output.faps, dtype=np.int64),
        values=values,
        raw_values=raw_values,
        pattern_indices=pattern_indices,
    )
