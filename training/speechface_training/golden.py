"""Golden vectors of the audio features, for the TypeScript port (`tests/fixtures/golden/`, format in its README).

For each preset and each fixture signal, one JSON file `features-<preset>-<signal>.json` holds the input samples
at the preset's rate (so feature parity is tested apart from resampling), the raw features (frames, dim) and the
causally and globally normalised features, with the normalisation statistics used. Arrays are base64 of
little-endian float32 (`encode_array` / `decode_array`). The features are computed from the float32 samples as
stored, so a port that reads the stored samples must reproduce them to the README's tolerance.

Signals (all deterministic):
  speech       GRID s1 clip bbaf3s (test split), 3 s, from tests/fixtures/audio/grid-s1-bbaf3s.wav (16 kHz 16-bit)
  silence      1 s of digital zeros
  white-noise  1 s of Gaussian noise, σ = 0.1, numpy default_rng(seed 20031401)
  sine-sweep   1 s exponential sweep 100 Hz → 0.45·fs, amplitude 0.5
  clipped      the speech clip from 0.7 s to 1.7 s, gain ×4, hard-clipped to [−1, 1]

Shipped models (`shipped-<name>-<signal>.json`): every model sidecar in public/models, run by the reference runtime on
the `speech` and `silence` signals of its preset (`write_shipped_goldens`; the `golden` command writes them too), so
the parity tests of both suites cover whatever ships, found in the folder, not named by hand.

Other fixture files (`model-*.json`, written by `export --model-goldens`) may share the folder.
"""

from __future__ import annotations

import base64
import json
from pathlib import Path
from typing import Any

import numpy as np
import soundfile

from speechface_training.atomic import write_json_atomic
from speechface_training.features import (
    PRESET_NAMES,
    FeatureError,
    causal_normalize,
    extract_features_at_rate,
    feature_dimension,
    feature_names,
    feature_statistics,
    global_normalize,
    preset_config,
    resample_to_rate,
)

GOLDEN_FORMAT = "speechface-golden-features"
GOLDEN_FORMAT_VERSION = 1
GOLDEN_SIGNAL_NAMES: tuple[str, ...] = ("speech", "silence", "white-noise", "sine-sweep", "clipped")
NOISE_SEED = 20031401  # fixed seed of the white-noise signal
# Tolerance the TypeScript features must meet against these files: |ts − golden| ≤ RTOL·|golden| + ATOL
RELATIVE_TOLERANCE = 1e-4
ABSOLUTE_TOLERANCE = 1e-4

REPOSITORY_ROOT = Path(__file__).resolve().parents[2]
SPEECH_WAV = REPOSITORY_ROOT / "tests" / "fixtures" / "audio" / "grid-s1-bbaf3s.wav"
SHIPPED_MODELS_DIR = REPOSITORY_ROOT / "public" / "models"
SHIPPED_GOLDEN_SIGNALS: tuple[str, ...] = ("speech", "silence")
SHIPPED_GOLDEN_PREFIX = "shipped-"
# The trained models' FAPs reach ~2600 units: float32 sums in another order (onnxruntime-web's wasm kernels against
# MLAS, the batch against the sequence model) differ there by ~5e-4 units, so the absolute term is 2e-3 FAP units
# (invisible on a face); the relative term is the feature goldens'.
SHIPPED_FAP_TOLERANCE = {"relative": 1e-4, "absolute": 2e-3}


def encode_array(values: np.ndarray) -> dict[str, Any]:
    """{"dtype": "float32", "shape": [...], "data": base64 of the little-endian float32 bytes, C order}."""
    array = np.ascontiguousarray(np.asarray(values, dtype="<f4"))
    return {"dtype": "float32", "shape": list(array.shape), "data": base64.b64encode(array.tobytes()).decode()}


def decode_array(encoded: dict[str, Any]) -> np.ndarray:
    """Inverse of `encode_array` → float32 array of the stored shape."""
    if encoded.get("dtype") != "float32":
        raise FeatureError("INVALID_GOLDEN", f"golden arrays are float32, got {encoded.get('dtype')!r}")
    flat = np.frombuffer(base64.b64decode(encoded["data"]), dtype="<f4")
    return flat.reshape(encoded["shape"]).astype(np.float32)


def load_speech_clip(path: Path = SPEECH_WAV) -> tuple[np.ndarray, float]:
    """The fixture speech clip: (N,) float64 in [−1, 1] (16-bit PCM / 32768) and its rate, Hz."""
    if not path.is_file():
        raise FeatureError("MISSING_FIXTURE", f"{path} not found: run from a repository checkout (tests/fixtures)")
    pcm, rate_hz = soundfile.read(str(path), dtype="int16")
    return pcm.astype(np.float64) / 32768.0, float(rate_hz)


def golden_signal(name: str, sample_rate_hz: float, *, speech_path: Path = SPEECH_WAV) -> np.ndarray:
    """Fixture signal `name` at `sample_rate_hz`: (N,) float32 (the exact samples stored in the golden file)."""
    if name in ("speech", "clipped"):
        speech, rate_hz = load_speech_clip(speech_path)
        if name == "clipped":
            speech = np.clip(4.0 * speech[int(0.7 * rate_hz) : int(1.7 * rate_hz)], -1.0, 1.0)
        signal = resample_to_rate(speech, rate_hz, sample_rate_hz)
        return np.clip(signal, -1.0, 1.0).astype(np.float32)  # resampling may overshoot full scale a little
    count = int(round(sample_rate_hz))  # 1 s
    if name == "silence":
        return np.zeros(count, dtype=np.float32)
    if name == "white-noise":
        return (0.1 * np.random.default_rng(NOISE_SEED).standard_normal(count)).astype(np.float32)
    if name == "sine-sweep":
        start_hz, end_hz, duration_s = 100.0, 0.45 * sample_rate_hz, 1.0
        t = np.arange(count) / sample_rate_hz
        rate = np.log(end_hz / start_hz)
        phase = 2.0 * np.pi * start_hz * duration_s / rate * (np.exp(t / duration_s * rate) - 1.0)
        return (0.5 * np.sin(phase)).astype(np.float32)
    raise FeatureError("UNKNOWN_GOLDEN_SIGNAL", f"no golden signal {name!r}; choose one of {list(GOLDEN_SIGNAL_NAMES)}")


def normalization_statistics(preset: str, *, speech_path: Path = SPEECH_WAV) -> tuple[np.ndarray, np.ndarray]:
    """The statistics the goldens normalise with: mean and std of the speech clip's raw features, float32-rounded
    (so the JSON lists are exact), std floored at 1e-3 before rounding."""
    config = preset_config(preset)
    raw = extract_features_at_rate(golden_signal("speech", config.sampleRateHz, speech_path=speech_path), config)
    mean, std = feature_statistics([raw])
    return mean.astype(np.float32).astype(np.float64), np.maximum(std, 1e-3).astype(np.float32).astype(np.float64)


def compute_golden(
    preset: str, signal_name: str, *, statistics: tuple[np.ndarray, np.ndarray], speech_path: Path = SPEECH_WAV
) -> dict[str, Any]:
    """The golden record of one preset and one signal (JSON-ready)."""
    config = preset_config(preset)
    samples = golden_signal(signal_name, config.sampleRateHz, speech_path=speech_path)  # (N,) float32
    raw = extract_features_at_rate(samples.astype(np.float64), config)  # (frames, dim)
    mean, std = statistics
    causal, _ = causal_normalize(raw, config, prior_mean=mean, prior_std=std)
    return {
        "format": GOLDEN_FORMAT,
        "formatVersion": GOLDEN_FORMAT_VERSION,
        "generator": "python -m speechface_training golden --out tests/fixtures/golden",
        "preset": preset,
        "signal": signal_name,
        "features": config.to_dict(),
        "featureNames": feature_names(config),
        "featureDimension": feature_dimension(config),
        "sampleRateHz": config.sampleRateHz,
        "sampleCount": int(samples.shape[0]),
        "frameCount": int(raw.shape[0]),
        "tolerance": {"relative": RELATIVE_TOLERANCE, "absolute": ABSOLUTE_TOLERANCE},
        "normalization": {"mean": mean.tolist(), "std": std.tolist()},
        "samples": encode_array(samples),
        "raw": encode_array(raw),
        "causalNormalized": encode_array(causal),
        "globalNormalized": encode_array(global_normalize(raw, config, mean=mean, std=std)),
    }


def golden_file_name(preset: str, signal_name: str) -> str:
    """`features-<preset>-<signal>.json`."""
    return f"features-{preset}-{signal_name}.json"


def write_goldens(out_dir: Path, *, speech_path: Path = SPEECH_WAV) -> list[Path]:
    """Write every preset × signal golden into `out_dir` (created if needed); returns the paths written."""
    out_dir.mkdir(parents=True, exist_ok=True)
    written = []
    for preset in PRESET_NAMES:
        statistics = normalization_statistics(preset, speech_path=speech_path)
        for signal_name in GOLDEN_SIGNAL_NAMES:
            record = compute_golden(preset, signal_name, statistics=statistics, speech_path=speech_path)
            path = out_dir / golden_file_name(preset, signal_name)
            write_json_atomic(path, record, indent=1)  # an interrupted run leaves the old file, never a part
            written.append(path)
    return written


def read_golden(path: Path) -> dict[str, Any]:
    """Read a golden file, with its arrays decoded to float32 numpy arrays."""
    record = json.loads(Path(path).read_text(encoding="utf-8"))
    if record.get("format") != GOLDEN_FORMAT or record.get("formatVersion") != GOLDEN_FORMAT_VERSION:
        raise FeatureError("INVALID_GOLDEN", f"{path} is not a {GOLDEN_FORMAT} v{GOLDEN_FORMAT_VERSION} file")
    for key in ("samples", "raw", "causalNormalized", "globalNormalized"):
        record[key] = decode_array(record[key])
    return record


def shipped_sidecars(models_dir: Path = SHIPPED_MODELS_DIR) -> list[Path]:
    """Every model sidecar in the shipped models' folder (a `*.json` whose `format` is "speechface-model"), by name."""
    found = []
    for path in sorted(Path(models_dir).glob("*.json")):
        try:
            if json.loads(path.read_text(encoding="utf-8")).get("format") == "speechface-model":
                found.append(path)
        except (ValueError, AttributeError):
            continue
    return found


def shipped_golden_file_name(model_name: str, signal_name: str) -> str:
    """`shipped-<model>-<signal>.json`."""
    return f"{SHIPPED_GOLDEN_PREFIX}{model_name}-{signal_name}.json"


def compute_shipped_golden(sidecar_path: Path, signal_name: str, *, golden_dir: Path) -> dict[str, Any]:
    """A shipped model's golden on one signal: `export.compute_model_golden` on the feature golden of its preset,
    without the input windows and the decoded frames (hundreds of KiB for a long context; the FAP frames from the
    samples check the whole pipeline), with `modelPath` (from the repository root) and SHIPPED_FAP_TOLERANCE."""
    from speechface_training.export import compute_model_golden

    preset = json.loads(Path(sidecar_path).read_text(encoding="utf-8"))["preset"]
    feature_golden = Path(golden_dir) / golden_file_name(preset, signal_name)
    if not feature_golden.is_file():
        raise FeatureError("MISSING_FIXTURE", f"{feature_golden} not found: the feature goldens come first")
    record = compute_model_golden(Path(sidecar_path), feature_golden)
    for key in ("windows", "decoded"):
        record.pop(key, None)
    resolved = Path(sidecar_path).resolve()
    try:
        record["modelPath"] = resolved.relative_to(REPOSITORY_ROOT).as_posix()
    except ValueError:
        record["modelPath"] = resolved.as_posix()
    record["generator"] = "python -m speechface_training golden --out tests/fixtures/golden"
    record["tolerance"] = {**record["tolerance"], "windowsAndFapsFromSamples": dict(SHIPPED_FAP_TOLERANCE)}
    return record


def write_shipped_goldens(out_dir: Path, *, models_dir: Path = SHIPPED_MODELS_DIR) -> list[Path]:
    """`shipped-<model>-<signal>.json` for every shipped sidecar and SHIPPED_GOLDEN_SIGNALS, from the feature
    goldens in `out_dir`; removes the `shipped-*.json` of models that no longer ship. Returns the paths written."""
    written = []
    for sidecar_path in shipped_sidecars(models_dir):
        for signal_name in SHIPPED_GOLDEN_SIGNALS:
            record = compute_shipped_golden(sidecar_path, signal_name, golden_dir=out_dir)
            path = Path(out_dir) / shipped_golden_file_name(sidecar_path.stem, signal_name)
            write_json_atomic(path, record)
            written.append(path)
    for stale in sorted(Path(out_dir).glob(f"{SHIPPED_GOLDEN_PREFIX}*.json")):
        if stale not in written:
            stale.unlink()
    return written
