"""Feature configuration: every number the TypeScript port needs to reproduce the features, and the two presets.

`FeatureConfig.to_dict()` is exactly the sidecar's `features` object (docs/contract.md): field names in camelCase,
sub-configurations as nested objects, an absent block as `null`. `FeatureConfig.from_dict()` reads it back after
checking it against the sidecar schema's `$defs/features` (speechface_training/sidecar.schema.json, the one written
form of these fields, types and limits), so unknown or missing keys, a sidecar written by a newer package, fail
loudly instead of silently; `validate_config` then makes the checks across fields.

Per-frame feature vector, in this order (each block only when its sub-configuration is present):
  lpcc1..N   LPC cepstra (`lpc`)
  logmel1..N log mel band energies in dB (`mel`)
  rplp1..N   RASTA-PLP cepstra (`rastaPlp`)
  f0         log2(F0 / pitch.referenceHz) on voiced frames, pitch.unvoicedValue on unvoiced frames
  voicing    YIN periodicity in [0, 1] (only when pitch.includeVoicing)
  energy     frame log energy in dBFS (`energy`)

Preset `paper` (Chen et al. 2003): 8040 Hz, 156-sample Hamming window, hop 90 samples (89.3 frames/s),
"16 mixed LPC and RASTA-PLP coefficients + 2 prosodic parameters = 18". The paper does not say how the 16 are
split; the abstract says the network maps "cepstral coefficients", so we read the 16 as cepstra, split evenly:
8 LPC cepstra (c1..c8 of a 10th-order LPC model: the fs/1000 + 2 rule at 8 kHz, enough poles for 4 formants)
and 8 RASTA-PLP cepstra (c1..c8 of an 8th-order all-pole model of the RASTA-filtered auditory spectrum, near the
5th–8th order Hermansky recommends). The two prosodic parameters are F0 and energy. c0 (the log gain) is left
out of both cepstra because energy carries the level.

Preset `default` (ours): 16 kHz, 25 ms Hamming window, 10 ms hop, 24 log mel bands (60–7600 Hz) + 12 RASTA-PLP
cepstra + F0 + voicing + energy = 39 per frame. Mel bands keep the spectral detail the lips shape; RASTA-PLP
cepstra are robust to channel and speaker; per-utterance causal normalisation (running mean and variance with a
2 s time constant, see `normalization.py`) removes the microphone's and the room's fixed colouring and the
speaker's level and pitch register. Every feature is frame-local and causal: F0 looks back, not ahead, so the
features add no look-ahead (`feature_lookahead_seconds` returns 0); the whole 60 ms budget is left to the model.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

from speechface_training.features.errors import FeatureError

CONFIG_FORMAT_VERSION = 1


@dataclass(frozen=True)
class LpcConfig:
    """LPC cepstra: autocorrelation LPC (Levinson–Durbin) of the pre-emphasised Hamming-windowed frame."""

    order: int = 10  # all-pole model order p; fs/1000 + 2 at 8 kHz
    cepstrumCount: int = 8  # cepstra c1..cN kept (c0, the log gain, is never kept)
    autocorrelationFloor: float = 1e-9  # added to r[0] (amplitude² summed over the frame) so silence gives a = 0


@dataclass(frozen=True)
class MelConfig:
    """Log mel band energies: HTK mel triangles (no area normalisation) over the power spectrum, in dB."""

    bandCount: int = 24  # triangular bands
    lowHz: float = 60.0  # lower edge of the first triangle, Hz
    highHz: float = 7600.0  # upper edge of the last triangle, Hz (below 8 kHz Nyquist, above most codecs' cut)
    melScale: str = "htk"  # mel(f) = 2595·log10(1 + f/700)
    powerFloor: float = 1e-10  # band power floor before log10 (power spectrum units, see spectrum.py): -100 dB


@dataclass(frozen=True)
class RastaPlpConfig:
    """RASTA-PLP (Hermansky 1990; Hermansky & Morgan 1994; as in D. Ellis's rastamat), see rasta_plp.py."""

    bandCount: int = 17  # critical bands, centres equally spaced in Bark from lowHz to highHz (ceil(bark(fs/2))+1)
    lowHz: float = 0.0  # centre of the first band, Hz
    highHz: float = 4020.0  # centre of the last band, Hz (Nyquist)
    barkScale: str = "hermansky"  # bark(f) = 6·asinh(f/600)
    maskingCurve: str = "hermansky1990"  # trapezoid in Bark: 10^(2.5(Δ+0.5)) below, 1 in ±0.5, 10^(-(Δ-0.5)) above
    logFloor: float = 1e-10  # band power floor before the natural log (power spectrum units)
    rastaNumerator: tuple[float, ...] = (0.2, 0.1, 0.0, -0.1, -0.2)  # FIR part, applied to x[t], x[t-1]..x[t-4]
    rastaPole: float = 0.94  # IIR part: y[t] = Σ b_k x[t-k] + pole·y[t-1] (rastamat's 0.94; Hermansky 1994: 0.98)
    equalLoudness: str = "hermansky1990"  # E(f) = (f²/(f²+1.6e5))² · (f²+1.44e6)/(f²+9.61e6), f in Hz
    compressionExponent: float = 0.33  # intensity-loudness power law (cube root)
    order: int = 8  # all-pole model order of the auditory spectrum
    cepstrumCount: int = 8  # cepstra c1..cN kept
    lifterExponent: float = 0.0  # c_n ← c_n · n^lifterExponent; 0 = no lifter (normalisation evens the scales)
    autocorrelationFloor: float = 1e-9  # added to r[0] before Levinson–Durbin


@dataclass(frozen=True)
class PitchConfig:
    """F0 by YIN (de Cheveigné & Kawahara 2002) over the frame, with lags reaching back before it (no look-ahead)."""

    method: str = "yin"
    minHz: float = 60.0  # lowest F0 searched, Hz: sets the longest lag, hence the history the tracker needs
    maxHz: float = 400.0  # highest F0 searched, Hz
    threshold: float = 0.4  # YIN threshold on d'; voiced below it. Chosen on 12 GRID val clips: best voicing
    # agreement with Praat (0.965 both presets; 0.3 → 0.949, 0.5 → 0.964/0.973 with more octave errors)
    minEnergyDb: float = -60.0  # frames quieter than this (frame energy, dBFS) are unvoiced whatever YIN says
    referenceHz: float = 50.0  # f0 feature = log2(F0 / referenceHz): > 0 for every voiced F0 ≥ minHz > 50 Hz
    unvoicedValue: float = 0.0  # f0 feature on unvoiced frames (below every voiced value)
    includeVoicing: bool = False  # also emit `voicing` = clip(1 − d'(τ*), 0, 1)


@dataclass(frozen=True)
class EnergyConfig:
    """Frame log energy: 10·log10(mean of the raw frame's squared samples), dBFS (a full-scale sine is -3.01)."""

    floorDb: float = -100.0  # energy floor, dBFS: digital silence gives this, never -inf


@dataclass(frozen=True)
class NormalizationConfig:
    """How the runtime normalises the features before the network (normalization.py)."""

    kind: str = "causal"  # "causal": running statistics per utterance; "global": fixed mean/std from training
    timeConstantSeconds: float = 2.0  # causal: forgetting time constant of the running mean and variance, s
    priorWeightSeconds: float = 1.0  # causal: the sidecar's mean/std count as this much audio already seen, s
    stdFloor: float = 1e-3  # both: std below this is taken as this (feature units), so constants give 0, not NaN


@dataclass(frozen=True)
class FeatureConfig:
    """All parameters of one feature preset; `to_dict()` is the sidecar's `features` object."""

    preset: str  # preset name: "paper" or "default"
    sampleRateHz: float  # the rate features are computed at; the runtime resamples to it, Hz
    windowLengthSamples: int  # analysis window (frame) length, samples
    hopLengthSamples: int  # frame step, samples
    fftSize: int  # FFT length, ≥ window; the frame is zero-padded at its end
    window: str  # "hamming": w[n] = 0.54 − 0.46·cos(2πn/(N−1)), symmetric
    preEmphasis: float  # y[n] = x[n] − α·x[n−1], with x[−1] = 0, over the whole signal; used by LPC and mel
    lpc: LpcConfig | None
    mel: MelConfig | None
    rastaPlp: RastaPlpConfig | None
    pitch: PitchConfig
    energy: EnergyConfig
    normalization: NormalizationConfig
    formatVersion: int = CONFIG_FORMAT_VERSION  # bumped whenever the maths or the fields change

    def to_dict(self) -> dict[str, Any]:
        """The sidecar's `features` object: JSON-ready, camelCase, tuples as lists."""
        return _to_json_value(self)

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> FeatureConfig:
        """Inverse of `to_dict`; raises `FeatureError("INVALID_FEATURE_CONFIG")` on unknown, missing or wrong fields."""
        if not isinstance(data, dict):
            raise FeatureError("INVALID_FEATURE_CONFIG", "the features object must be a JSON object")
        if data.get("formatVersion") != CONFIG_FORMAT_VERSION:
            raise FeatureError(
                "INVALID_FEATURE_CONFIG",
                f"features.formatVersion is {data.get('formatVersion')!r}; this package reads "
                f"{CONFIG_FORMAT_VERSION}. Re-export the model with a matching speechface-training.",
            )
        problems = _features_schema_problems(data)
        if problems:
            raise FeatureError(
                "INVALID_FEATURE_CONFIG",
                "features: " + "; ".join(problems[:6]) + ". Write it with FeatureConfig.to_dict().",
            )
        config = _from_json_value(cls, data, "features")
        validate_config(config)
        return config


@lru_cache(maxsize=1)
def _features_validator() -> Any:
    from jsonschema import Draft202012Validator

    from speechface_training.sidecar import sidecar_schema

    return Draft202012Validator({"$ref": "#/$defs/features", "$defs": sidecar_schema()["$defs"]})


def _features_schema_problems(data: dict[str, Any]) -> list[str]:
    """Where `data` breaks the schema's `$defs/features`, as `path: message` (empty when it conforms)."""
    errors = sorted(_features_validator().iter_errors(data), key=lambda error: list(map(str, error.absolute_path)))
    return [f"{'/'.join(map(str, error.absolute_path)) or '(top level)'}: {error.message}"[:300] for error in errors]


def _to_json_value(value: Any) -> Any:
    if dataclasses.is_dataclass(value):
        return {field.name: _to_json_value(getattr(value, field.name)) for field in dataclasses.fields(value)}
    if isinstance(value, tuple):
        return [_to_json_value(item) for item in value]
    return value


_SUB_CONFIGS: dict[str, type] = {
    "lpc": LpcConfig,
    "mel": MelConfig,
    "rastaPlp": RastaPlpConfig,
    "pitch": PitchConfig,
    "energy": EnergyConfig,
    "normalization": NormalizationConfig,
}


def _from_json_value(cls: type, data: dict[str, Any], where: str) -> Any:
    """The dataclass of an object that already conforms to the schema (fields, types and bounds are checked)."""
    values: dict[str, Any] = {}
    for field in dataclasses.fields(cls):
        raw = data[field.name]
        if cls is FeatureConfig and field.name in _SUB_CONFIGS:
            values[field.name] = None if raw is None else _from_json_value(_SUB_CONFIGS[field.name], raw, field.name)
        else:
            values[field.name] = _converted_value(raw, str(field.type), f"{where}.{field.name}")
    return cls(**values)


def _converted_value(raw: Any, type_name: str, where: str) -> Any:
    """`raw` (already of the schema's type) as the field's Python type; numbers must also be finite (JSON read
    leniently, or a dict built in code, can carry NaN, which no schema bound catches)."""
    numbers = raw if isinstance(raw, list) else [raw]
    if type_name in ("int", "float") or type_name.startswith("tuple"):
        if not all(isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x) for x in numbers):
            raise FeatureError("INVALID_FEATURE_CONFIG", f"{where} must be finite, got {raw!r}")
    if type_name == "int":
        return int(raw)
    if type_name == "float":
        return float(raw)
    if type_name.startswith("tuple"):
        return tuple(float(item) for item in raw)
    return raw


def validate_config(config: FeatureConfig) -> None:
    """Raise `FeatureError("INVALID_FEATURE_CONFIG")` naming the first impossible parameter."""

    def fail(message: str) -> None:
        raise FeatureError("INVALID_FEATURE_CONFIG", message)

    if not (math.isfinite(config.sampleRateHz) and config.sampleRateHz > 0):
        fail(f"sampleRateHz must be a positive number of Hz, got {config.sampleRateHz}")
    if config.windowLengthSamples < 2 or config.hopLengthSamples < 1:
        fail("windowLengthSamples must be ≥ 2 and hopLengthSamples ≥ 1")
    if config.fftSize < config.windowLengthSamples:
        fail(f"fftSize ({config.fftSize}) must be ≥ windowLengthSamples ({config.windowLengthSamples})")
    if config.window != "hamming":
        fail(f"window must be 'hamming', got {config.window!r}")
    if not 0.0 <= config.preEmphasis < 1.0:
        fail(f"preEmphasis must be in [0, 1), got {config.preEmphasis}")
    nyquist_hz = config.sampleRateHz / 2
    if config.lpc is not None and not 1 <= config.lpc.order < config.windowLengthSamples:
        fail(f"lpc.order must be in [1, window), got {config.lpc.order}")
    if config.mel is not None:
        mel = config.mel
        if not 0 <= mel.lowHz < mel.highHz <= nyquist_hz or mel.bandCount < 1 or mel.melScale != "htk":
            fail(f"mel needs 0 ≤ lowHz < highHz ≤ {nyquist_hz} Hz, bandCount ≥ 1, melScale 'htk'")
    if config.rastaPlp is not None:
        plp = config.rastaPlp
        if not 0 <= plp.lowHz < plp.highHz <= nyquist_hz or plp.bandCount < 3:
            fail(f"rastaPlp needs 0 ≤ lowHz < highHz ≤ {nyquist_hz} Hz and bandCount ≥ 3")
        if not 1 <= plp.order < plp.bandCount:
            fail(f"rastaPlp.order must be in [1, bandCount), got {plp.order}")
        if len(plp.rastaNumerator) != 5 or not 0 <= plp.rastaPole < 1:
            fail("rastaPlp.rastaNumerator must have 5 taps and rastaPole must be in [0, 1)")
    pitch = config.pitch
    if pitch.method != "yin" or not 0 < pitch.minHz < pitch.maxHz < nyquist_hz / 2:
        fail(f"pitch needs method 'yin' and 0 < minHz < maxHz < {nyquist_hz / 2} Hz")
    if not 0 < pitch.referenceHz < pitch.minHz:
        fail("pitch.referenceHz must be below pitch.minHz so that every voiced f0 feature is > 0")
    if config.normalization.kind not in ("causal", "global"):
        fail(f"normalization.kind must be 'causal' or 'global', got {config.normalization.kind!r}")
    if config.normalization.timeConstantSeconds <= 0 or config.normalization.stdFloor <= 0:
        fail("normalization.timeConstantSeconds and stdFloor must be > 0")


def paper_config() -> FeatureConfig:
    """Chen et al. 2003: 8040 Hz, 156/90 Hamming, 8 LPCC + 8 RASTA-PLP cepstra + F0 + energy = 18."""
    return FeatureConfig(
        preset="paper",
        sampleRateHz=8040.0,  # the paper's rate
        windowLengthSamples=156,  # 19.4 ms, the paper's window
        hopLengthSamples=90,  # 11.2 ms, the paper's hop
        fftSize=256,  # next power of two above the window
        window="hamming",  # the paper's window
        preEmphasis=0.97,  # the usual first-order pre-emphasis for LPC (not stated in the paper)
        lpc=LpcConfig(order=10, cepstrumCount=8),
        mel=None,
        rastaPlp=RastaPlpConfig(bandCount=17, lowHz=0.0, highHz=4020.0, order=8, cepstrumCount=8),
        pitch=PitchConfig(minHz=60.0, maxHz=400.0, includeVoicing=False),
        energy=EnergyConfig(),
        normalization=NormalizationConfig(kind="global"),  # a fixed z-score, as a 2003 BP network would use
    )


def default_config() -> FeatureConfig:
    """Ours: 16 kHz, 25/10 ms, 24 log mel + 12 RASTA-PLP cepstra + F0 + voicing + energy = 39, causal norm."""
    return FeatureConfig(
        preset="default",
        sampleRateHz=16000.0,  # wide-band speech; every browser rate resamples to it cheaply
        windowLengthSamples=400,  # 25 ms
        hopLengthSamples=160,  # 10 ms: 100 frames/s
        fftSize=512,
        window="hamming",
        preEmphasis=0.97,
        lpc=None,  # the mel bands and PLP cepstra carry the envelope; LPCC adds nothing robust
        mel=MelConfig(bandCount=24, lowHz=60.0, highHz=7600.0),
        rastaPlp=RastaPlpConfig(bandCount=21, lowHz=0.0, highHz=8000.0, order=12, cepstrumCount=12),
        pitch=PitchConfig(minHz=60.0, maxHz=500.0, includeVoicing=True),  # up to children's F0
        energy=EnergyConfig(),
        normalization=NormalizationConfig(kind="causal", timeConstantSeconds=2.0, priorWeightSeconds=1.0),
    )


PRESET_NAMES: tuple[str, ...] = ("paper", "default")


def preset_config(name: str) -> FeatureConfig:
    """The `FeatureConfig` of preset `name` ("paper" or "default")."""
    if name == "paper":
        return paper_config()
    if name == "default":
        return default_config()
    raise FeatureError(
        "UNKNOWN_FEATURE_PRESET", f"no feature preset named {name!r}; choose one of {list(PRESET_NAMES)}"
    )


@dataclass(frozen=True)
class PresetTiming:
    """The context window and target rate each preset's model uses (the sidecar's `context` and frame rate)."""

    pastFrames: int  # feature frames before the centre frame
    futureFrames: int  # feature frames after the centre frame (look-ahead)
    outputFrameRateHz: float  # target (FAP) frame rate, Hz


def preset_timing(name: str) -> PresetTiming:
    """Paper: 6 stacked frames (3 past, centre, 2 future) = 108 inputs, 15 fps targets. Default: a suggestion
    (the training code may choose another) of 20 past + 2 future frames at 10 ms, 25 fps targets (the video rate):
    look-ahead (2·160 + 200)/16000 = 32.5 ms, inside the 60 ms budget."""
    if name == "paper":
        return PresetTiming(pastFrames=3, futureFrames=2, outputFrameRateHz=15.0)
    if name == "default":
        return PresetTiming(pastFrames=20, futureFrames=2, outputFrameRateHz=25.0)
    raise FeatureError(
        "UNKNOWN_FEATURE_PRESET", f"no feature preset named {name!r}; choose one of {list(PRESET_NAMES)}"
    )


def feature_names(config: FeatureConfig) -> list[str]:
    """Names of the per-frame features, in order; `len(...)` is `featureDimension`."""
    names: list[str] = []
    if config.lpc is not None:
        names += [f"lpcc{n}" for n in range(1, config.lpc.cepstrumCount + 1)]
    if config.mel is not None:
        names += [f"logmel{n}" for n in range(1, config.mel.bandCount + 1)]
    if config.rastaPlp is not None:
        names += [f"rplp{n}" for n in range(1, config.rastaPlp.cepstrumCount + 1)]
    names.append("f0")
    if config.pitch.includeVoicing:
        names.append("voicing")
    names.append("energy")
    return names


def feature_dimension(config: FeatureConfig) -> int:
    """Number of features per frame (`featureDimension` in the sidecar)."""
    return len(feature_names(config))


def feature_lookahead_seconds(config: FeatureConfig) -> float:
    """Audio the features need after the end of their frame, in seconds: 0 for both presets.

    Every feature is computed from the frame's own samples and, for F0, samples before it (YIN's lags reach back
    up to ceil(fs/minHz)+1 samples before the frame start, zeros before the signal start). RASTA is causal; its
    band-pass delays the band trajectories by about 2 frames, which is latency the model learns, not look-ahead.
    The contract's look-ahead is then (futureFrames·hop + window/2)/fs plus this (0).
    """
    del config
    return 0.0


def pitch_history_samples(config: FeatureConfig) -> int:
    """Samples before a frame's start that the F0 tracker reads: the longest YIN lag + 1 (for interpolation)."""
    return max_yin_lag(config) + 1


def max_yin_lag(config: FeatureConfig) -> int:
    """Longest YIN lag searched, samples: ceil(fs / minHz)."""
    return int(math.ceil(config.sampleRateHz / config.pitch.minHz))


def min_yin_lag(config: FeatureConfig) -> int:
    """Shortest YIN lag searched, samples: max(2, floor(fs / maxHz))."""
    return max(2, int(math.floor(config.sampleRateHz / config.pitch.maxHz)))
