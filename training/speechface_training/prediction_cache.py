"""A cache of reference-runtime predictions for the evaluations (evaluate, closure_eval, robustness).

The unseen set, the s1 test split and the robustness conditions run every model over hundreds of utterances; a model
that did not change (the shipped `default` and `paper`) need not run again when a new one is added. An entry is
keyed by the SHA-256 of the model (its sidecar JSON less `DESCRIPTIVE_FIELDS`, and the ONNX files it names) and of
the audio (float64 samples and the rate), so any change to either misses; each is one .npz written atomically, and
one that does not load is computed again. Set by `use_cache(folder)`; off (every call predicts) until then.
"""

from __future__ import annotations

import hashlib
import json
from functools import lru_cache
from pathlib import Path

import numpy as np

_CACHE_DIR: Path | None = None
DESCRIPTIVE_FIELDS = frozenset({"name", "modelFile", "metrics", "training", "createdBy"})


def use_cache(folder: Path | None) -> None:
    """Cache predictions under `folder` (None: no cache) for every later `predict`."""
    global _CACHE_DIR
    _CACHE_DIR = folder


@lru_cache(maxsize=64)
def _model_key(sidecar_path: str, modified_ns: int) -> str:
    digest = hashlib.sha256()
    path = Path(sidecar_path)
    sidecar = json.loads(path.read_bytes())
    # What describes a model but changes no prediction: its name, file names, provenance and figures (export
    # --evaluation writes `metrics`), so a model exported again under another name still hits.
    described = {k: v for k, v in sidecar.items() if k not in DESCRIPTIVE_FIELDS}
    described["sequence"] = {k: v for k, v in (sidecar.get("sequence") or {}).items() if k != "modelFile"}
    digest.update(json.dumps(described, sort_keys=True).encode())
    for name in (sidecar.get("modelFile"), (sidecar.get("sequence") or {}).get("modelFile")):
        if name:  # a file the runtime does not read (the sequence model) may be absent
            named = path.parent / name
            digest.update(named.read_bytes() if named.is_file() else f"absent {name}".encode())
    return digest.hexdigest()[:32]


def model_key(sidecar_path: Path) -> str:
    path = Path(sidecar_path).resolve()
    return _model_key(str(path), path.stat().st_mtime_ns)


def audio_key(samples: np.ndarray, sample_rate_hz: float) -> str:
    digest = hashlib.sha256(np.ascontiguousarray(samples, dtype=np.float64).tobytes())
    digest.update(repr(float(sample_rate_hz)).encode())
    return digest.hexdigest()[:32]


def predict(
    sidecar_path: Path, samples: np.ndarray, sample_rate_hz: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(times_s (N,), fap_ids (K,), values (N, K) FAP units) of `runtime.predict_faps`, from the cache when set."""
    from speechface_training.runtime import predict_faps

    path = None
    if _CACHE_DIR is not None:
        path = _CACHE_DIR / model_key(sidecar_path) / f"{audio_key(samples, sample_rate_hz)}.npz"
        if path.is_file():
            try:
                with np.load(path) as entry:
                    return entry["times_s"], entry["fap_ids"], entry["values"]
            except (OSError, ValueError, KeyError):
                pass  # a broken entry is computed again
    track = predict_faps(sidecar_path, samples, sample_rate_hz)
    result = (np.asarray(track.times_s), np.asarray(track.fap_ids), np.asarray(track.values))
    if path is not None:
        from speechface_training.atomic import replace_atomic

        path.parent.mkdir(parents=True, exist_ok=True)
        partial = path.with_name(f".{path.stem}.partial.npz")
        np.savez(partial, times_s=result[0], fap_ids=result[1], values=result[2])
        replace_atomic(partial, path)
    return result
