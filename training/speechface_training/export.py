"""ONNX export and the JSON sidecar (docs/contract.md, `formatVersion` 1).

`export_model` writes `NAME.onnx` (one file, weights inside, opset 17, dynamic batch) and `NAME.json` side by side,
then checks that onnxruntime reproduces torch on random windows to 1e-5 (relative to each output's magnitude)
and refuses to leave a model behind that does not. A convolutional network also gets `NAME.sequence.onnx`, itself over
a run of frames, checked equal to `NAME.onnx` and named in the sidecar's `sequence` (sequence_export.py), and
`NAME.streaming.onnx`, the same network carrying its convolutions' state, named in `streaming` (streaming_export.py).
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import torch
from torch import nn

from speechface_training import __version__
from speechface_training.atomic import PARTIAL_SUFFIX, replace_atomic, write_json_atomic, write_text_atomic
from speechface_training.decode import Smoothing, smooth_frames
from speechface_training.sequence_export import max_scaled_difference
from speechface_training.sidecar import SIDECAR_FORMAT, SIDECAR_FORMAT_VERSION, check_sidecar, sidecar_json_text

ONNX_OPSET = 17
INPUT_NAME = "features"
OUTPUT_NAME = "output"
# onnxruntime vs torch: |onnx − torch| ≤ 1e-5 · (1 + rms_k) for output k, rms_k its RMS over the test batch. Relative
# to the output's magnitude because float32 itself resolves only ~6e-5 at 500 FAP units; for bit probabilities in
# [0, 1] it is 1e-5 to 2e-5 absolute.
TORCH_ONNX_TOLERANCE = 1e-5


class ExportError(RuntimeError):
    """The export could not produce a model that honours the contract; the message says why."""


@dataclass(frozen=True)
class ModelDescription:
    """Everything the sidecar states about a model besides its weights."""

    name: str  # file stem: NAME.onnx / NAME.json
    preset: str  # "paper" or "default"
    features: dict[str, Any]  # the FeatureConfig as features/config.py serialises it
    feature_names: list[str]  # (D,)
    normalization: dict[str, Any]  # {"kind": "global"|"causal", "mean": (D,), "std": (D,), ...}
    past_frames: int  # feature frames before the centre frame
    future_frames: int  # feature frames after it
    feature_lookahead_s: float  # look-ahead inside one feature (beyond the frame's own window), seconds
    output_frame_rate_hz: float  # model output frames per second
    output_faps: list[int]  # (K,) FAP numbers, in output order
    decode: dict[str, Any]  # {"kind": "direct"} or {"kind": "binary_pattern", "bits": 5}
    smoothing: Smoothing
    patterns: dict[str, Any] | None = None  # {"faps": (K,), "centroids": (P, K)} for binary_pattern
    training: dict[str, Any] = field(default_factory=dict)
    metrics: dict[str, Any] = field(default_factory=dict)

    @property
    def window_frames(self) -> int:
        return self.past_frames + 1 + self.future_frames

    @property
    def output_dimension(self) -> int:
        return int(self.decode["bits"]) if self.decode["kind"] == "binary_pattern" else len(self.output_faps)

    def lookahead_seconds(self) -> float:
        """Audio needed after an output frame's time t_n: the context's future frames, half a window, any look-ahead
        inside a feature, and the smoothing's future model frames."""
        sample_rate_hz = float(self.features["sampleRateHz"])
        window = int(self.features["windowLengthSamples"])
        hop = int(self.features["hopLengthSamples"])
        context_s = (self.future_frames * hop + window / 2) / sample_rate_hz
        smoothing_s = self.smoothing.lookahead_frames / self.output_frame_rate_hz
        return context_s + self.feature_lookahead_s + smoothing_s


def build_sidecar(description: ModelDescription) -> dict[str, Any]:
    """The sidecar as a JSON-ready dict, checked against sidecar.schema.json and across its fields."""
    d = description
    dimension = len(d.feature_names)
    if d.decode["kind"] not in ("direct", "binary_pattern"):
        raise ExportError(f"decode.kind must be 'direct' or 'binary_pattern', got {d.decode['kind']!r}")
    for key in ("mean", "std"):
        if len(d.normalization[key]) != dimension:
            raise ExportError(f"normalization.{key} has {len(d.normalization[key])} entries, features have {dimension}")
        if not all(math.isfinite(v) for v in d.normalization[key]):
            raise ExportError(f"normalization.{key} has non-finite entries: recompute the statistics")
    if min(d.normalization["std"]) <= 0:
        raise ExportError("normalization.std must be > 0 everywhere (floor tiny deviations before exporting)")
    sidecar: dict[str, Any] = {
        "format": SIDECAR_FORMAT,
        "formatVersion": SIDECAR_FORMAT_VERSION,
        "name": d.name,
        "preset": d.preset,
        "modelFile": f"{d.name}.onnx",
        "features": d.features,
        "featureNames": list(d.feature_names),
        "featureDimension": dimension,
        "normalization": d.normalization,
        "context": {"pastFrames": d.past_frames, "futureFrames": d.future_frames},
        "lookaheadSeconds": round(d.lookahead_seconds(), 6),
        "input": {"name": INPUT_NAME, "shape": ["batch", d.window_frames, dimension]},
        "output": {
            "name": OUTPUT_NAME,
            "frameRateHz": d.output_frame_rate_hz,
            "faps": list(d.output_faps),
            "units": "FAP",
        },
        "decode": d.decode,
        "smoothing": d.smoothing.to_json(),
        "training": d.training,
        "metrics": d.metrics,
        "createdBy": f"speechface-training {__version__}",
    }
    if d.decode["kind"] == "binary_pattern":
        if d.patterns is None:
            raise ExportError("a binary_pattern model needs its pattern book (patterns.faps, patterns.centroids)")
        centroids = np.asarray(d.patterns["centroids"], dtype=np.float64)
        if centroids.ndim != 2 or centroids.shape[1] != len(d.output_faps):
            raise ExportError(f"patterns.centroids must be [patterns, {len(d.output_faps)}], got {centroids.shape}")
        if centroids.shape[0] > 2 ** int(d.decode["bits"]):
            raise ExportError(f"{centroids.shape[0]} patterns do not fit in {d.decode['bits']} bits")
        if list(d.patterns["faps"]) != list(d.output_faps):
            raise ExportError("patterns.faps must equal output.faps (the centroids' columns are the output FAPs)")
        sidecar["patterns"] = {"faps": list(d.output_faps), "centroids": centroids.round(4).tolist()}
    check_sidecar(sidecar, f"the sidecar of {d.name!r}")
    return sidecar


def export_onnx(model: nn.Module, *, window_frames: int, feature_dimension: int, path: Path) -> None:
    """Write `model` as a single-file ONNX model: input `features` (batch, T, D) → `output` (batch, outputs)."""
    example = torch.zeros(1, window_frames, feature_dimension)
    write_onnx(model, example, path, dynamic_axes={INPUT_NAME: {0: "batch"}, OUTPUT_NAME: {0: "batch"}})


def write_onnx(model: nn.Module, example: torch.Tensor, path: Path, *, dynamic_axes: dict[str, dict[int, str]]) -> None:
    """Export `model` (in eval mode) traced on `example` as one ONNX file at `path`, `features` in, `output` out."""
    path.parent.mkdir(parents=True, exist_ok=True)
    finished = path.with_name(f".{path.name}.export{PARTIAL_SUFFIX}")  # moved into place once whole
    torch.onnx.export(
        model.eval(),
        (example,),
        str(finished),
        input_names=[INPUT_NAME],
        output_names=[OUTPUT_NAME],
        dynamic_axes=dynamic_axes,
        opset_version=ONNX_OPSET,
        dynamo=False,  # the TorchScript exporter: one file, small graph, no onnxscript rewrite passes
    )
    replace_atomic(finished, path)


def max_torch_onnx_difference(
    model: nn.Module, onnx_path: Path, *, window_frames: int, feature_dimension: int
) -> float:
    """Largest |onnx − torch| / (1 + rms_k) over 64 seeded random windows (rms_k: output k's RMS over them)."""
    import onnxruntime

    generator = torch.Generator().manual_seed(1234)
    windows = torch.randn(64, window_frames, feature_dimension, generator=generator)  # (64, T, D)
    with torch.no_grad():
        expected = model.eval()(windows).numpy()  # (64, outputs)
    session = onnxruntime.InferenceSession(str(onnx_path), providers=["CPUExecutionProvider"])
    (actual,) = session.run([OUTPUT_NAME], {INPUT_NAME: windows.numpy()})
    return max_scaled_difference(actual, expected)


def export_model(model: nn.Module, description: ModelDescription, out_dir: Path) -> tuple[Path, Path]:
    """Write NAME.onnx + NAME.json into `out_dir`; returns their paths. Raises ExportError if ONNX ≠ torch."""
    sidecar = build_sidecar(description)
    onnx_path = out_dir / f"{description.name}.onnx"
    json_path = out_dir / f"{description.name}.json"
    dimension = len(description.feature_names)
    export_onnx(model, window_frames=description.window_frames, feature_dimension=dimension, path=onnx_path)
    difference = max_torch_onnx_difference(
        model, onnx_path, window_frames=description.window_frames, feature_dimension=dimension
    )
    if not difference <= TORCH_ONNX_TOLERANCE:
        onnx_path.unlink(missing_ok=True)
        raise ExportError(f"onnxruntime differs from torch by {difference:.3g} (> {TORCH_ONNX_TOLERANCE}): not written")
    # NAME.sequence.onnx, the same network over a run of frames, when the network has that form (sequence_export.py)
    from speechface_training.sequence_export import write_sequence_model

    sequence = write_sequence_model(model, sidecar, onnx_path=onnx_path, feature_dimension=dimension)
    if sequence is not None:
        sidecar["sequence"] = sequence
        # and NAME.streaming.onnx, the network carrying its convolutions' state for live streams (streaming_export.py)
        from speechface_training.streaming_export import write_streaming_model

        sidecar["streaming"] = write_streaming_model(model, sidecar, onnx_path=onnx_path, feature_dimension=dimension)
        check_sidecar(sidecar, f"the sidecar of {description.name!r}")
    write_text_atomic(json_path, sidecar_json_text(sidecar))
    return onnx_path, json_path


RANDOM_FIXTURE_FAPS: tuple[int, ...] = (3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 16, 17, 19, 20, 31, 32, 33, 34, 48, 49, 50)


def random_fixture(preset: str, *, seed: int = 0) -> tuple[nn.Module, ModelDescription]:
    """A random-weight model with a real sidecar (real feature configuration; made-up normalisation statistics and,
    for `paper`, a made-up pattern book, all declared in `training`), for developing and testing runtimes.

    The paper fixture's output layer is scaled ×8 so its sigmoid outputs sit far from the 0.5 bit threshold on most
    inputs: a runtime that differs by float rounding then decodes the same patterns.
    """
    from speechface_training.features.config import (
        feature_lookahead_seconds,
        feature_names,
        preset_config,
        preset_timing,
    )

    torch.manual_seed(seed)
    rng = np.random.default_rng(seed)
    config = preset_config(preset)
    timing = preset_timing(preset)
    names = feature_names(config)
    dimension = len(names)
    normalization = {
        "kind": config.normalization.kind,
        "mean": [round(0.1 * i, 4) for i in range(dimension)],  # made up: 0.1·i
        "std": [round(1.0 + 0.05 * i, 4) for i in range(dimension)],  # made up: 1 + 0.05·i
    }
    training = {
        "data": "none: RANDOM WEIGHTS, a fixture for runtime tests, not a model",
        "seed": seed,
        "normalization": "made up: mean_i = 0.1·i, std_i = 1 + 0.05·i",
    }
    faps = list(RANDOM_FIXTURE_FAPS)
    if preset == "paper":
        from speechface_training.models import PaperNet, PaperNetConfig

        window = timing.pastFrames + 1 + timing.futureFrames
        model: nn.Module = PaperNet(PaperNetConfig(context_frames=window, feature_dimension=dimension, output_bits=5))
        with torch.no_grad():
            model.output.weight.mul_(8.0)
        centroids = rng.normal(0.0, 150.0, size=(29, len(faps))).round(1)  # (29, K) made-up FAP values
        training["patterns"] = "made up: 29 centroids drawn from N(0, 150²) FAP units"
        description = ModelDescription(
            name="random-paper", preset=preset, features=config.to_dict(), feature_names=names,
            normalization=normalization, past_frames=timing.pastFrames, future_frames=timing.futureFrames,
            feature_lookahead_s=feature_lookahead_seconds(config), output_frame_rate_hz=timing.outputFrameRateHz,
            output_faps=faps, decode={"kind": "binary_pattern", "bits": 5}, smoothing=Smoothing(3),
            patterns={"faps": faps, "centroids": centroids.tolist()}, training=training,
        )  # fmt: skip
    elif preset == "default":
        from speechface_training.models import DefaultNet, DefaultNetConfig

        # the window is the network's receptive field: 26 past + centre + 4 future frames (52.5 ms look-ahead)
        net_config = DefaultNetConfig(feature_dimension=dimension, output_dimension=len(faps))
        model = DefaultNet(net_config)
        model.set_output_statistics(torch.zeros(len(faps)), torch.full((len(faps),), 100.0))  # ~100 FAP units
        training["outputScale"] = "made up: outputs de-standardised with mean 0, std 100 FAP units"
        description = ModelDescription(
            name="random-default", preset=preset, features=config.to_dict(), feature_names=names,
            normalization=normalization, past_frames=net_config.past_frames, future_frames=net_config.future_frames,
            feature_lookahead_s=feature_lookahead_seconds(config), output_frame_rate_hz=timing.outputFrameRateHz,
            output_faps=faps, decode={"kind": "direct"}, smoothing=Smoothing(1), training=training,
        )  # fmt: skip
    else:
        raise ExportError(f"unknown preset {preset!r}: choose 'paper' or 'default'")
    return model.eval(), description


def renamed(description: ModelDescription, name: str) -> ModelDescription:
    import dataclasses

    return dataclasses.replace(description, name=name)


def from_run(
    run_dir: Path, *, name: str | None = None, metrics: dict | None = None
) -> tuple[nn.Module, ModelDescription]:
    """Rebuild a trained model from `train`'s output folder (run.json + checkpoint.pt) and describe it."""
    from speechface_training.models import DefaultNet, DefaultNetConfig, PaperNet, PaperNetConfig

    run_dir = Path(run_dir)
    run_path = run_dir / "run.json"
    if not run_path.is_file():
        raise ExportError(f"{run_path} does not exist: pass the --out folder of a finished `train` run")
    run = json.loads(run_path.read_text(encoding="utf-8"))
    preset = run["preset"]
    model_config = dict(run["model_config"])
    if preset == "paper":
        model: nn.Module = PaperNet(PaperNetConfig(**model_config))
        bits = model_config["output_bits"]
        decode = {"kind": "binary_pattern", "bits": bits}
    elif "architecture" in model_config:  # issue 9's designs (models/phonetic.py), `default`'s contract
        from speechface_training.models.phonetic import PhoneticNet, PhoneticNetConfig

        for key in ("dilations", "phone_offsets_frames"):
            model_config[key] = tuple(model_config[key])
        model = PhoneticNet(PhoneticNetConfig(**model_config))
        decode = {"kind": "direct"}
    else:
        model_config["dilations"] = tuple(model_config["dilations"])
        model = DefaultNet(DefaultNetConfig(**model_config))
        decode = {"kind": "direct"}
    model.load_state_dict(torch.load(run_dir / "checkpoint.pt", weights_only=True))
    timing = run["timing"]
    data = run["data"]
    training = {
        "data": f"{run.get('data_name', 'prepared data')} at {data['prepared']}: {data['train_clips']} train clips "
        f"({data['augmented_copies']} augmented copies each), {data['val_clips']} validation clips",
        "seed": run["config"]["seed"],
        "epochs": run["metrics"]["epochs"],
        "stoppedBy": run["metrics"]["stopped_by"],
        "seconds": run["seconds"],
        "validation": {k: v for k, v in run["metrics"].items() if k not in ("epochs", "stopped_by")},
    }
    description = ModelDescription(
        name=name or preset,
        preset=preset,
        features=run["features"],
        feature_names=run["feature_names"],
        normalization=run["normalization"],
        past_frames=timing["past_frames"],
        future_frames=timing["future_frames"],
        feature_lookahead_s=run["feature_lookahead_s"],
        output_frame_rate_hz=timing["output_frame_rate_hz"],
        output_faps=run["output_faps"],
        decode=decode,
        smoothing=Smoothing(run["smoothing_frames"]),
        patterns=run["patterns"],
        training=training,
        metrics=metrics or {},
    )
    return model.eval(), description


MODEL_GOLDEN_FORMAT = "speechface-golden-model"
MODEL_GOLDEN_FORMAT_VERSION = 1


def compute_model_golden(sidecar_path: Path, feature_golden_path: Path) -> dict[str, Any]:
    """One model golden: the fixture model run by the reference runtime on one feature golden's samples.

    Stored (arrays as golden.encode_array, float32 base64): the output frame times (N,), centre frames c_n (N,),
    the normalised input windows (N, T, D), the raw model outputs (N, outputs), the decoded FAPs before smoothing
    (N, K), the smoothed FAPs (N, K) and, for binary_pattern, the pattern per frame and the smallest |output − 0.5|
    (how far the closest bit is from flipping).
    """
    from speechface_training.golden import encode_array, read_golden
    from speechface_training.runtime import (
        centre_feature_frames,
        decode_outputs,
        load_model,
        model_windows,
        run_model,
    )

    golden = read_golden(feature_golden_path)
    model = load_model(sidecar_path)
    sidecar = model.sidecar
    samples = golden["samples"].astype(np.float64)
    rate = float(golden["sampleRateHz"])
    times_s, windows = model_windows(sidecar, samples, rate)
    outputs = run_model(model, windows)
    decoded, patterns = decode_outputs(sidecar, outputs)
    smoothed = smooth_frames(decoded, sidecar.smoothing)
    features = sidecar.features
    centres = centre_feature_frames(
        len(times_s),
        frame_rate_hz=sidecar.output.frame_rate_hz,
        sample_rate_hz=float(features.sampleRateHz),
        window=features.windowLengthSamples,
        hop=features.hopLengthSamples,
    )
    record: dict[str, Any] = {
        "format": MODEL_GOLDEN_FORMAT,
        "formatVersion": MODEL_GOLDEN_FORMAT_VERSION,
        "model": Path(sidecar_path).name,
        "featureGolden": Path(feature_golden_path).name,
        "preset": golden["preset"],
        "signal": golden["signal"],
        "sampleRateHz": rate,
        "sampleCount": int(len(samples)),
        "outputFrameCount": int(len(times_s)),
        "centreFrames": centres.tolist(),
        "times": encode_array(times_s),
        "windows": encode_array(windows),
        "outputs": encode_array(outputs),
        "decoded": encode_array(decoded),
        "faps": encode_array(smoothed),
        "fapIds": list(sidecar.output.faps),
        "tolerance": {
            "outputsFromWindows": {"relative": 1e-5, "absolute": 1e-5},
            "windowsAndFapsFromSamples": {"relative": 1e-4, "absolute": 1e-4},
        },
    }
    if patterns is not None:
        record["patternIndices"] = patterns.tolist()
        record["minimumBitMargin"] = float(np.min(np.abs(outputs - 0.5))) if len(outputs) else None
    return record


def write_model_goldens(golden_dir: Path, *, fixtures_dir: Path) -> list[Path]:
    """`model-<preset>-<signal>.json` for every `features-<preset>-<signal>.json` in `golden_dir`, from the fixture
    model `random-<preset>` in `fixtures_dir`; returns the paths written."""
    written = []
    for feature_golden in sorted(Path(golden_dir).glob("features-*.json")):
        preset = feature_golden.stem.split("-")[1]
        sidecar_path = Path(fixtures_dir) / f"random-{preset}.json"
        if not sidecar_path.is_file():
            raise ExportError(f"no fixture model {sidecar_path}: run `export --random-fixture {preset}` first")
        record = compute_model_golden(sidecar_path, feature_golden)
        path = Path(golden_dir) / feature_golden.name.replace("features-", "model-", 1)
        write_json_atomic(path, record)
        written.append(path)
    if not written:
        raise ExportError(f"no features-*.json in {golden_dir}: run `python -m speechface_training golden` first")
    return written


def benchmark_onnx(onnx_path: Path, *, window_frames: int, feature_dimension: int, calls: int = 2000) -> dict:
    """Streaming cost on one core: onnxruntime (1 intra-op thread) on one window per call, as a live stream runs it.

    Returns the median and 90th percentile milliseconds per output frame over `calls` calls after 100 warm-up calls.
    On a shared, loaded machine the median is the fair figure: the tail measures the neighbours.
    """
    import time

    import onnxruntime

    options = onnxruntime.SessionOptions()
    options.intra_op_num_threads = 1
    options.inter_op_num_threads = 1
    session = onnxruntime.InferenceSession(str(onnx_path), options, providers=["CPUExecutionProvider"])
    window = np.random.default_rng(0).standard_normal((1, window_frames, feature_dimension)).astype(np.float32)
    for _ in range(100):
        session.run([OUTPUT_NAME], {INPUT_NAME: window})
    times_ms = np.empty(calls)
    for i in range(calls):
        started = time.perf_counter()
        session.run([OUTPUT_NAME], {INPUT_NAME: window})
        times_ms[i] = (time.perf_counter() - started) * 1000.0
    return {
        "msPerFrameMedian": round(float(np.median(times_ms)), 4),
        "msPerFrameP90": round(float(np.percentile(times_ms, 90)), 4),
        "calls": calls,
        "how": "onnxruntime CPU, 1 thread, batch 1 (one output frame per call)",
    }


def metrics_from_evaluation(evaluation: dict, model_name: str, *, split: str = "test") -> dict[str, Any]:
    """This model's and the baselines' figures on `split` from `evaluate`'s evaluation.json, for the sidecar."""
    rows = {p["name"]: p for p in evaluation["predictors"]}
    if model_name not in rows:
        raise ExportError(f"the evaluation has no predictor {model_name!r}; it has {sorted(rows)}")

    def summary(row: dict) -> dict[str, Any]:
        scores = row["splits"][split]
        keys = ("clips", "frames", "error_square", "rms_frame_error_fap", "mouth_opening_r", "mouth_width_r",
                "pattern_accuracy", "offset_ms", "rmse_per_fap")  # fmt: skip
        return {"kind": row["kind"], **{key: scores.get(key) for key in keys}}

    return {
        "split": split,
        "data": evaluation["data"].get("name"),
        "evalFaps": evaluation["evalFaps"],
        "errorSquare": "equation (1), ||X - Y||_F / ||X||_F over evalFaps (speechface_training/metrics.py)",
        "model": summary(rows[model_name]),
        "baselines": {name: summary(row) for name, row in rows.items() if row["kind"] != "model"},
        "otherModels": {
            name: summary(row) for name, row in rows.items() if row["kind"] == "model" and name != model_name
        },
    }


def write_model_card(json_path: Path, *, limits: list[str], robustness: dict | None = None) -> Path:
    """NAME.md beside NAME.json: what the model is, its data and licence, its figures (from the sidecar), limits."""
    sidecar = json.loads(Path(json_path).read_text(encoding="utf-8"))
    metrics, training = sidecar.get("metrics", {}), sidecar.get("training", {})
    features = sidecar["features"]
    onnx_kib = (Path(json_path).parent / sidecar["modelFile"]).stat().st_size / 1024
    lines = [
        f"# Model card: `{sidecar['name']}` (preset `{sidecar['preset']}`)",
        "",
        f"Files: `{sidecar['modelFile']}` (ONNX, opset 17, {onnx_kib:.0f} KiB)"
        f" and `{Path(json_path).name}` (sidecar, docs/contract.md). Written by `{sidecar.get('createdBy')}`.",
        "",
        "## What it does",
        "",
        f"Mono speech at any rate (resampled to {features['sampleRateHz']:g} Hz) → {len(sidecar['featureNames'])} "
        f"features per {features['hopLengthSamples'] / features['sampleRateHz'] * 1000:g} ms frame "
        f"({features['windowLengthSamples'] / features['sampleRateHz'] * 1000:.1f} ms window), normalised "
        f"`{sidecar['normalization']['kind']}` → a window of {sidecar['context']['pastFrames']} past + 1 + "
        f"{sidecar['context']['futureFrames']} future frames → MPEG-4 FAPs {sidecar['output']['faps']} in FAP units "
        f"at {sidecar['output']['frameRateHz']:g} frames/s (decode `{sidecar['decode']['kind']}`, smoothing "
        f"{sidecar['smoothing']}). Look-ahead {sidecar['lookaheadSeconds'] * 1000:.1f} ms.",
        "",
        "## Training data and licence",
        "",
        "Trained on the GRID audio-visual corpus, speaker s1: GRID corpus, Cooke et al. 2006, CC BY 4.0 — M. Cooke,"
        ' J. Barker, S. Cunningham and X. Shao, "An audio-visual corpus for speech perception and automatic speech'
        ' recognition", J. Acoust. Soc. Am. 120(5), 2006. FAP targets were tracked from the videos with the'
        " MediaPipe face mesh (Apache-2.0) by `python -m speechface_training prepare`.",
        "",
        f"- {training.get('data')}",
        f"- seed {training.get('seed')}, {training.get('epochs')} epochs, stopped by: {training.get('stoppedBy')};"
        f" seconds: {training.get('seconds')}",
        "",
    ]
    if "model" in metrics:
        m, baselines = metrics["model"], metrics["baselines"]
        lines += [
            f"## Figures on the `{metrics['split']}` split ({m['clips']} clips never trained on)",
            "",
            f"From `python -m speechface_training evaluate` ({metrics['errorSquare']}; 0 perfect, 1 = neutral face).",
            "",
            "| predictor | eq. (1) | RMS frame error (FAP units) | mouth opening r (mean) | mouth width r (mean) |",
            "| --- | --- | --- | --- | --- |",
        ]

        def row(name: str, s: dict) -> str:
            def fmt(value: Any, spec: str) -> str:
                return "n/a" if value is None else format(value, spec)

            opening = (s.get("mouth_opening_r") or {}).get("mean")
            width = (s.get("mouth_width_r") or {}).get("mean")
            return (f"| {name} | {fmt(s['error_square'], '.4f')} | {fmt(s['rms_frame_error_fap'], '.1f')} |"
                    f" {fmt(opening, '.3f')} | {fmt(width, '.3f')} |")  # fmt: skip

        lines.append(row(f"**{sidecar['name']}** (this model)", m))
        lines += [row(f"{name} (other model)", s) for name, s in metrics.get("otherModels", {}).items()]
        lines += [row(f"{name} ({s['kind']})", s) for name, s in baselines.items()]
        lines.append("")
    if robustness is not None:
        names = list(next(iter(robustness["errorSquare"].values())))
        lines += [
            f"## Robustness: eq. (1) on {robustness['clips']} `{robustness['split']}` clips with perturbed audio",
            "",
            "From `speechface_training/robustness.py` (fixed perturbations; the default model trained on random ones "
            "of the same kinds, the paper model on clean audio).",
            "",
            "| audio | " + " | ".join(names) + " |",
            "| --- |" + " --- |" * len(names),
            *[
                f"| {c} | " + " | ".join(f"{s[n]:.4f}" for n in names) + " |"
                for c, s in robustness["errorSquare"].items()
            ],
            "",
        ]
    validation = training.get("validation", {})
    if validation:
        lines += ["## Validation (during training, `val` split)", ""]
        lines += [f"- {k}: {v:.4g}" if isinstance(v, float) else f"- {k}: {v}"
                  for k, v in validation.items() if "by_fap" not in k]  # fmt: skip
        lines.append("")
    cost = metrics.get("runtimeCost")
    if cost:
        speed = f"{cost['msPerFrameMedian']} ms per output frame (median; p90 {cost['msPerFrameP90']} ms)"
        lines += ["## Cost", "", f"{speed}, {cost['how']}, on the 2-core development machine shared with others.", ""]
    lines += ["## Known limits", "", *[f"- {limit}" for limit in limits], ""]
    card = Path(json_path).with_suffix(".md")
    write_text_atomic(card, "\n".join(lines))
    return card


KNOWN_LIMITS: dict[str, list[str]] = {
    "paper": [
        "One speaker (GRID s1, a male British English speaker) and the 51-word GRID grammar: other voices, languages "
        "and free speech are outside its training data; it has no augmentation and a global (not per-utterance) "
        "normalisation, so level, microphone and room changes shift its inputs.",
        "The output is one of the pattern book's faces per frame: the face can only be one of those poses, and a "
        "single flipped output bit jumps to an unrelated pattern (the moving average softens, not removes, this).",
        "Look-ahead includes the smoothing's one frame at 15 fps (see lookaheadSeconds): not for lowest-latency use.",
        "Head rotation (FAPs 48-50) is not in the pattern book: the head stays still.",
    ],
    "default": [
        "Trained on one speaker (GRID s1, male, British English, read GRID-grammar sentences). Augmentation (speed/"
        "pitch/formant shift by resampling 0.85-1.25, gain, telephone band, synthetic reverberation, noise) and "
        "causal per-utterance normalisation aim at other voices, microphones and rooms, but they are not "
        "measured here: evaluate on your own speakers (`evaluate --videos DIR`).",
        "Predicts the average face for a sound: expressive brows, blinks and head motion (FAPs 19-22, 31-36, "
        "48-50) are barely predictable from audio and stay close to the speaker's mean; lips and jaw carry the "
        "signal.",
        "Targets come from a face tracker (MediaPipe face mesh), not markers: tracker noise and its smoothing "
        "bound what the model can learn, most for lip protrusion and eyelids.",
    ],
}
