"""The model sidecar (docs/contract.md): its one schema, the checks every reader and writer makes, a typed view.

`sidecar.schema.json` (beside this file) is the contract written once. `check_sidecar` validates a JSON value
against it (jsonschema, Draft 2020-12) and then makes the checks across fields that a schema cannot state;
`export` runs it on every sidecar it writes and `read_sidecar` on every sidecar it reads, which then returns a
typed, frozen `Sidecar` instead of a dict. The TypeScript runtime's hand validation is tested against the same
schema (tests/unit/contract/). The schema's maxima bound what a sidecar can make a runtime allocate.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np

from speechface_training.decode import DecodeError, Smoothing
from speechface_training.features.config import FeatureConfig, feature_dimension
from speechface_training.features.errors import FeatureError

SIDECAR_SCHEMA_PATH = Path(__file__).with_name("sidecar.schema.json")
SIDECAR_FORMAT = "speechface-model"
SIDECAR_FORMAT_VERSION = 1
# The largest sidecar read, bytes (1 MiB; the shipped ones are under 40 kB): larger is refused before parsing, as the
# TypeScript runtime's SIDECAR_MAX_BYTES (src/inference/sidecar.ts) does; docs/contract.md states it.
SIDECAR_MAX_BYTES = 1_048_576


class RuntimeInputError(ValueError):
    """Bad audio or a bad sidecar given to the runtime; `code` names the problem, the message says the fix."""

    def __init__(self, code: str, message: str) -> None:
        super().__init__(f"{code}: {message}")
        self.code = code


@lru_cache(maxsize=1)
def sidecar_schema() -> dict[str, Any]:
    return json.loads(SIDECAR_SCHEMA_PATH.read_text(encoding="utf-8"))


@lru_cache(maxsize=1)
def _validator() -> Any:
    from jsonschema import Draft202012Validator

    schema = sidecar_schema()
    Draft202012Validator.check_schema(schema)
    return Draft202012Validator(schema)


def _incompatible(source: str, problem: str) -> RuntimeInputError:
    return RuntimeInputError(
        "MODEL_INCOMPATIBLE",
        f"{source}: {problem}. Fix: use a model exported by this version of speechface_training "
        "(`python -m speechface_training export`), or correct the field named",
    )


def schema_errors(value: Any) -> list[str]:
    """Every place where `value` breaks sidecar.schema.json, as `path: message` (empty when it conforms)."""

    def where(error: Any) -> str:
        return "/".join(str(part) for part in error.absolute_path) or "(top level)"

    errors = sorted(_validator().iter_errors(value), key=lambda error: list(map(str, error.absolute_path)))
    return [f"{where(error)}: {error.message}"[:300] for error in errors]


def cross_field_errors(value: dict[str, Any]) -> list[str]:
    """The checks between fields that the schema cannot state; `value` must already conform to the schema."""
    problems: list[str] = []
    dimension = value["featureDimension"]
    for name, items in (
        ("featureNames", value["featureNames"]),
        ("normalization.mean", value["normalization"]["mean"]),
        ("normalization.std", value["normalization"]["std"]),
    ):
        if len(items) != dimension:
            problems.append(f"{name} has {len(items)} entries but featureDimension is {dimension}")
    context = value["context"]
    window_frames = context["pastFrames"] + 1 + context["futureFrames"]
    shape = value["input"]["shape"]
    if shape[1] != window_frames or shape[2] != dimension:
        problems.append(f"input.shape is {shape}; expected ['batch', {window_frames}, {dimension}]")
    try:
        config = FeatureConfig.from_dict(value["features"])
    except FeatureError as error:
        problems.append(str(error))
    else:
        if feature_dimension(config) != dimension:
            problems.append(
                f"the features give {feature_dimension(config)} values per frame but featureDimension is {dimension}"
            )
        if config.normalization.kind != value["normalization"]["kind"]:
            problems.append(
                f"normalization.kind {value['normalization']['kind']!r} differs from features.normalization.kind "
                f"{config.normalization.kind!r}"
            )
    decode, patterns = value["decode"], value.get("patterns")
    if patterns is not None:
        faps = patterns["faps"]
        if faps != value["output"]["faps"]:
            problems.append(f"patterns.faps {faps} differ from output.faps {value['output']['faps']}")
        widths = {len(row) for row in patterns["centroids"]}
        if widths != {len(faps)}:
            problems.append(f"patterns.centroids rows have {sorted(widths)} values; expected {len(faps)} (one per FAP)")
        if decode["kind"] == "binary_pattern" and len(patterns["centroids"]) > 2 ** decode["bits"]:
            problems.append(f"{len(patterns['centroids'])} patterns do not fit in decode.bits = {decode['bits']}")
    return problems


def check_sidecar(value: Any, source: str = "the sidecar") -> None:
    """Raise RuntimeInputError (MODEL_INCOMPATIBLE) naming every problem of `value` as a sidecar."""
    if not isinstance(value, dict) or value.get("format") != SIDECAR_FORMAT:
        raise _incompatible(source, f"'format' is not '{SIDECAR_FORMAT}'")
    if value.get("formatVersion") != SIDECAR_FORMAT_VERSION:
        raise _incompatible(
            source, f"formatVersion {value.get('formatVersion')!r}; this runtime reads {SIDECAR_FORMAT_VERSION}"
        )
    problems = schema_errors(value) or cross_field_errors(value)
    if problems:
        more = f" (and {len(problems) - 8} more)" if len(problems) > 8 else ""
        raise _incompatible(source, "; ".join(problems[:8]) + more)


def _refuse_constant(name: str) -> float:
    raise ValueError(f"{name} is not a JSON number")


def _check_sidecar_size(byte_count: int, source: str) -> None:
    if byte_count > SIDECAR_MAX_BYTES:
        raise RuntimeInputError(
            "MODEL_LOAD_FAILED",
            f"{source} is {byte_count} bytes, over the {SIDECAR_MAX_BYTES} bytes (1 MiB) a sidecar may have: it is not "
            "a model sidecar. Fix: pass the NAME.json next to NAME.onnx (the path probably names another file)",
        )


def parse_sidecar_text(text: str, source: str = "the sidecar") -> dict[str, Any]:
    """Strict JSON (NaN and Infinity refused: the browser's JSON.parse refuses them too), checked.

    Text over SIDECAR_MAX_BYTES (UTF-8) is refused with MODEL_LOAD_FAILED before it is parsed.
    """
    if len(text) * 4 > SIDECAR_MAX_BYTES:  # a code point is at most 4 UTF-8 bytes: encode only what could be over
        _check_sidecar_size(len(text.encode("utf-8")), source)
    try:
        value = json.loads(text, parse_constant=_refuse_constant)
    except ValueError as error:
        raise _incompatible(source, f"is not valid JSON ({error})") from error
    check_sidecar(value, source)
    return value


def sidecar_json_text(value: dict[str, Any]) -> str:
    """The file text of a sidecar, checked first: a writer never leaves a sidecar the runtimes would refuse."""
    source = f"the sidecar of {value.get('name')!r}"
    check_sidecar(value, source)
    try:
        return json.dumps(value, indent=2, allow_nan=False) + "\n"
    except ValueError as error:  # NaN or Infinity somewhere (training or metrics figures): not JSON
        raise _incompatible(source, f"holds a value JSON cannot carry ({error}); replace NaN/Infinity") from error


@dataclass(frozen=True)
class Normalization:
    kind: str  # "global" or "causal" (features.normalization holds the constants)
    mean: np.ndarray  # (D,) float64 training-set feature means
    std: np.ndarray  # (D,) float64 training-set feature standard deviations, all > 0


@dataclass(frozen=True)
class OutputSpec:
    name: str  # the ONNX output's name
    frame_rate_hz: float  # model output frames per second
    faps: tuple[int, ...]  # (K,) FAP numbers, in output order; values in FAP units


@dataclass(frozen=True)
class PatternBook:
    faps: tuple[int, ...]  # (K,) FAP numbers of the centroid columns
    centroids: np.ndarray  # (P, K) float64 FAP units


@dataclass(frozen=True)
class Sidecar:
    """A checked sidecar, typed; `json` keeps the exact object read (for writers and model cards)."""

    name: str
    preset: str
    model_file: str  # relative to the sidecar
    features: FeatureConfig
    feature_names: tuple[str, ...]  # (D,)
    normalization: Normalization
    past_frames: int  # feature frames before the centre frame
    future_frames: int  # feature frames after it
    lookahead_seconds: float  # audio needed after an output frame's time, s
    input_name: str  # the ONNX input's name; shape (batch, window_frames, feature_dimension)
    output: OutputSpec
    decode_kind: str  # "direct" or "binary_pattern"
    decode_bits: int | None  # binary_pattern only
    patterns: PatternBook | None
    smoothing: Smoothing
    json: dict[str, Any]

    @property
    def feature_dimension(self) -> int:
        return len(self.feature_names)

    @property
    def window_frames(self) -> int:
        return self.past_frames + 1 + self.future_frames

    @staticmethod
    def from_json(value: dict[str, Any], source: str = "the sidecar") -> Sidecar:
        check_sidecar(value, source)
        patterns = value.get("patterns")
        try:
            smoothing = Smoothing.from_json(value["smoothing"])
        except DecodeError as error:
            raise _incompatible(source, str(error)) from error
        return Sidecar(
            name=value["name"],
            preset=value["preset"],
            model_file=value["modelFile"],
            features=FeatureConfig.from_dict(value["features"]),
            feature_names=tuple(value["featureNames"]),
            normalization=Normalization(
                kind=value["normalization"]["kind"],
                mean=np.asarray(value["normalization"]["mean"], dtype=np.float64),
                std=np.asarray(value["normalization"]["std"], dtype=np.float64),
            ),
            past_frames=value["context"]["pastFrames"],
            future_frames=value["context"]["futureFrames"],
            lookahead_seconds=float(value["lookaheadSeconds"]),
            input_name=value["input"]["name"],
            output=OutputSpec(
                name=value["output"]["name"],
                frame_rate_hz=float(value["output"]["frameRateHz"]),
                faps=tuple(value["output"]["faps"]),
            ),
            decode_kind=value["decode"]["kind"],
            decode_bits=value["decode"].get("bits"),
            patterns=None
            if patterns is None
            else PatternBook(faps=tuple(patterns["faps"]), centroids=np.asarray(patterns["centroids"], np.float64)),
            smoothing=smoothing,
            json=value,
        )


def read_sidecar(sidecar_path: Path | str) -> Sidecar:
    """Read and check NAME.json; raises RuntimeInputError (MODEL_NOT_FOUND, MODEL_LOAD_FAILED for a file over
    SIDECAR_MAX_BYTES, which is not read; MODEL_INCOMPATIBLE) naming the field."""
    path = Path(sidecar_path)
    if not path.is_file():
        raise RuntimeInputError("MODEL_NOT_FOUND", f"no sidecar at {path}: pass the NAME.json next to NAME.onnx")
    _check_sidecar_size(path.stat().st_size, str(path))
    return Sidecar.from_json(parse_sidecar_text(path.read_text(encoding="utf-8"), str(path)), str(path))


def preset_mismatches(sidecar: Sidecar) -> list[str]:
    """How `sidecar` disagrees with the preset it names (features, decode); empty when it matches."""
    from speechface_training.features.config import PRESET_NAMES, preset_config

    if sidecar.preset not in PRESET_NAMES:
        return [f"preset {sidecar.preset!r} is not one of {list(PRESET_NAMES)}"]
    problems = []
    expected = preset_config(sidecar.preset).to_dict()
    actual = sidecar.features.to_dict()
    differing = sorted(key for key in expected if expected[key] != actual.get(key))
    if differing:
        problems.append(f"its features differ from preset {sidecar.preset!r} in {differing}")
    expected_decode = "binary_pattern" if sidecar.preset == "paper" else "direct"
    if sidecar.decode_kind != expected_decode:
        problems.append(
            f"decode.kind is {sidecar.decode_kind!r}; preset {sidecar.preset!r} decodes {expected_decode!r}"
        )
    return problems
