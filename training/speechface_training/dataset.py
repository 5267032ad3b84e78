"""Training pairs from prepared clips: context windows of audio features → FAP targets at the model's frame rate.

For every prepared clip (and every augmented copy of its audio) this computes, exactly as the runtime does
(`runtime.py`): the signal resampled to the feature rate, the raw feature frames (F, D), the output frames
t_n = n / frameRateHz with their centre feature frames and clamped windows. The FAP target of output frame n is the
tracked FAP track linearly interpolated at t_n (the prepared tracks are at the video's 25 fps; the paper's targets
are at 15 fps); a target is valid only when both video frames around t_n had a tracked face.

Raw features are cached on disk (`CACHE/features/<config hash>/<clip>-<augmentation>.npy`), so a second run, or the
other preset's run on the same configuration, does not extract them again. Entries are written atomically
(`atomic.py`) and an entry that does not load as a finite (F, D) float32 array is computed again, not trusted.

Augmentation (the `default` preset; `Augmentation` documents each perturbation) perturbs the audio only; the face
targets stay those of the clean clip, time-scaled when the perturbation changes the speed.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from speechface_training.atomic import atomic_writer, remove_partials, write_json_atomic
from speechface_training.runtime import assemble_windows, centre_feature_frames, output_frame_count, resample

DEFAULT_OUTPUT_FAPS: tuple[int, ...] = (
    *(3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 16, 17),  # jaw, inner lips, lip protrusion
    *range(51, 61),  # outer lips
    *range(31, 37),  # eyebrows
    *range(19, 23),  # eyelids
    *(48, 49, 50),  # head pitch, yaw, roll
)


class DatasetError(ValueError):
    """Prepared data that cannot make training pairs; the message names the clip or setting and the fix."""


@dataclass(frozen=True)
class Augmentation:
    """One perturbation of a clip's audio, deterministic given its fields (the noise and RIR draw from `seed`).

    - speed_factor: the signal is read as if recorded at sample_rate × speed_factor (rounded to 100 Hz), so > 1
      raises pitch and formants together and shortens the clip (a smaller vocal tract, faster speech); face targets
      are time-scaled to match. 1 = unchanged.
    - gain_db: overall level change in dB (clipped to [-1, 1] afterwards, as a hot microphone would).
    - band_hz: (low, high) band-limit in Hz with 4th-order Butterworth filters (telephone, cheap microphones);
      None = full band.
    - reverb_rt60_s: reverberation time of a synthetic room impulse response (exponentially decaying noise,
      with the direct path); None = dry.
    - noise_snr_db: white noise added at this signal-to-noise ratio in dB (over the whole clip); None = none.
    """

    speed_factor: float = 1.0
    gain_db: float = 0.0
    band_hz: tuple[float, float] | None = None
    reverb_rt60_s: float | None = None
    noise_snr_db: float | None = None
    seed: int = 0

    def key(self) -> str:
        """A short stable name for caching: 'clean' for no perturbation."""
        if self == Augmentation():
            return "clean"
        text = json.dumps(asdict(self), sort_keys=True)
        return "aug-" + hashlib.sha1(text.encode()).hexdigest()[:12]

    def apply(self, samples: np.ndarray, sample_rate_hz: float) -> tuple[np.ndarray, float]:
        """(N,) float samples → (perturbed (N,) samples, the rate to read them at, Hz)."""
        from scipy.signal import butter, fftconvolve, sosfilt

        rng = np.random.default_rng(self.seed)
        signal = np.asarray(samples, dtype=np.float64)
        if self.reverb_rt60_s is not None:
            length = int(self.reverb_rt60_s * sample_rate_hz)
            t = np.arange(length) / sample_rate_hz
            rir = rng.standard_normal(length) * np.exp(-6.9 * t / self.reverb_rt60_s)  # −60 dB at RT60
            rir[0] = 0.0
            rir *= 0.5 / max(np.sqrt(np.sum(rir**2)), 1e-12)  # reverberant energy a quarter of the direct path's
            rir[0] = 1.0
            signal = fftconvolve(signal, rir)[: len(signal)]
        if self.band_hz is not None:
            low, high = self.band_hz
            nyquist = sample_rate_hz / 2
            sos = butter(4, [low / nyquist, min(high / nyquist, 0.99)], btype="bandpass", output="sos")
            signal = sosfilt(sos, signal)
        if self.noise_snr_db is not None:
            power = float(np.mean(signal**2)) + 1e-12
            signal = signal + rng.standard_normal(len(signal)) * np.sqrt(power / 10 ** (self.noise_snr_db / 10))
        signal = np.clip(signal * 10 ** (self.gain_db / 20), -1.0, 1.0)
        return signal, self.read_rate_hz(sample_rate_hz)

    def read_rate_hz(self, sample_rate_hz: float) -> float:
        """The rate the perturbed samples are read at: sample_rate × speed_factor rounded to a multiple of 100 Hz
        (so that the resampling ratio to the feature rate is a small fraction and the polyphase filter short)."""
        if self.speed_factor == 1.0:
            return float(sample_rate_hz)
        return float(round(sample_rate_hz * self.speed_factor / 100.0) * 100.0)


def draw_augmentations(count: int, *, seed: int) -> list[Augmentation]:
    """`count` random perturbations (fixed by `seed`), each combining several of the kinds in `Augmentation`."""
    rng = np.random.default_rng(seed)
    augmentations = []
    for index in range(count):
        augmentations.append(
            Augmentation(
                speed_factor=float(np.exp(rng.uniform(np.log(0.85), np.log(1.25)))),  # women's, children's voices
                gain_db=float(rng.uniform(-18.0, 6.0)),
                band_hz=((300.0, 3400.0) if rng.random() < 0.3 else None),
                reverb_rt60_s=(float(rng.uniform(0.2, 0.8)) if rng.random() < 0.5 else None),
                noise_snr_db=(float(rng.uniform(5.0, 30.0)) if rng.random() < 0.6 else None),
                seed=seed * 1000 + index,
            )
        )
    return augmentations


@dataclass(frozen=True)
class WindowTiming:
    sample_rate_hz: float  # feature sample rate
    window_samples: int
    hop_samples: int
    past_frames: int
    future_frames: int
    output_frame_rate_hz: float


@dataclass
class ClipPairs:
    """The training pairs of one (clip, augmentation): features stay per frame; windows are index rows into them."""

    name: str
    augmentation: str  # Augmentation.key()
    features: np.ndarray  # (F, D) float32 raw (un-normalised) feature frames
    window_index: np.ndarray  # (N, T) int64 into `features`, clamped as the runtime does
    centres: np.ndarray  # (N,) int64 unclamped centre feature frame c_n of each output frame
    targets: np.ndarray  # (N, K) float32 FAP units at the output frames; NaN where not valid
    valid: np.ndarray  # (N,) bool


def interpolate_track(
    frame_times_s: np.ndarray, values: np.ndarray, valid: np.ndarray, query_times_s: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Video-rate track (T,), (T, K), (T,) → values at (N,) query times (N, K) and their validity (N,).

    Linear between the two surrounding video frames; valid only if both are valid and the query is inside the
    track (no extrapolation, no inventing frames the tracker lost).
    """
    upper = np.searchsorted(frame_times_s, query_times_s, side="right")  # (N,) first frame after t
    upper = np.clip(upper, 1, len(frame_times_s) - 1)
    lower = upper - 1
    span = frame_times_s[upper] - frame_times_s[lower]
    weight = np.clip((query_times_s - frame_times_s[lower]) / np.where(span > 0, span, 1.0), 0.0, 1.0)[:, None]
    inside = (query_times_s >= frame_times_s[0] - 1e-9) & (query_times_s <= frame_times_s[-1] + 1e-9)
    ok = inside & valid[lower] & valid[upper]
    out = (1 - weight) * values[lower] + weight * values[upper]  # (N, K)
    out[~ok] = np.nan
    return out.astype(np.float32), ok


class FeatureCache:
    """Raw feature frames on disk, keyed by the feature configuration, the clip and the augmentation."""

    def __init__(self, directory: Path, config_json: dict) -> None:
        digest = hashlib.sha1(json.dumps(config_json, sort_keys=True).encode()).hexdigest()[:12]
        self.directory = Path(directory) / "features" / digest
        self.directory.mkdir(parents=True, exist_ok=True)
        remove_partials(self.directory)  # what a run killed mid-write left behind
        write_json_atomic(self.directory / "config.json", config_json, indent=2)
        self.recomputed = 0  # entries that were present but did not load, so were computed again

    def _load(self, path: Path) -> np.ndarray | None:
        """The entry at `path`, or None when it is absent or not a whole, finite (F, D) float32 array."""
        if not path.is_file():
            return None
        try:
            features = np.load(path, allow_pickle=False)
        except (OSError, ValueError, EOFError):
            return None
        whole = features.ndim == 2 and features.dtype == np.float32 and bool(np.all(np.isfinite(features)))
        return features if whole else None

    def entry_path(self, clip: str, augmentation: str) -> Path:
        return self.directory / f"{clip}-{augmentation}.npy"

    def load(self, clip: str, augmentation: str) -> np.ndarray | None:
        """The whole entry of (clip, augmentation key), or None when it must be computed (absent or not whole)."""
        return self._load(self.entry_path(clip, augmentation))

    def put(self, clip: str, augmentation: str, features: np.ndarray) -> np.ndarray:
        """Write an entry atomically; returns it as the (F, D) float32 array stored."""
        path = self.entry_path(clip, augmentation)
        self.recomputed += path.exists()
        features = np.asarray(features, dtype=np.float32)
        with atomic_writer(path) as handle:
            np.save(handle, features)
        return features

    def get(self, clip: str, augmentation: str, compute: Callable[[], np.ndarray]) -> np.ndarray:
        cached = self.load(clip, augmentation)
        return cached if cached is not None else self.put(clip, augmentation, compute())


def clip_features(
    samples: np.ndarray,
    audio_rate_hz: float,
    augmentation: Augmentation,
    *,
    feature_rate_hz: float,
    extract: Callable[[np.ndarray], np.ndarray],
) -> np.ndarray:
    """Raw feature frames (F, D) of a clip's (N,) samples under `augmentation`: perturbed, resampled to the feature
    rate, then `extract` ((M,) samples at the feature rate → (F, D)). What `FeatureCache` holds per entry."""
    perturbed, read_rate_hz = augmentation.apply(samples, audio_rate_hz)
    return extract(resample(perturbed, read_rate_hz, feature_rate_hz))


def clip_pairs(
    *,
    name: str,
    samples: np.ndarray,
    audio_rate_hz: float,
    frame_times_s: np.ndarray,
    faps: np.ndarray,
    valid: np.ndarray,
    timing: WindowTiming,
    augmentation: Augmentation,
    extract: Callable[[np.ndarray], np.ndarray],
    cache: FeatureCache | None,
) -> ClipPairs:
    """The pairs of one clip under one augmentation. `extract` maps (M,) samples at the feature rate to (F, D)."""

    def compute() -> np.ndarray:
        return clip_features(
            samples, audio_rate_hz, augmentation, feature_rate_hz=timing.sample_rate_hz, extract=extract
        )

    key = augmentation.key()
    features = cache.get(name, key, compute) if cache is not None else np.asarray(compute(), dtype=np.float32)
    speed = augmentation.read_rate_hz(audio_rate_hz) / audio_rate_hz  # the effective speed factor
    # the resampled length, computed as resample_poly does, for the output frame count
    sample_count = int(np.ceil(len(samples) * timing.sample_rate_hz / (audio_rate_hz * speed)))
    count = output_frame_count(
        sample_count,
        sample_rate_hz=timing.sample_rate_hz,
        frame_rate_hz=timing.output_frame_rate_hz,
        feature_frames=features.shape[0],
    )
    centres = centre_feature_frames(
        count,
        frame_rate_hz=timing.output_frame_rate_hz,
        sample_rate_hz=timing.sample_rate_hz,
        window=timing.window_samples,
        hop=timing.hop_samples,
    )
    index_frames = np.arange(max(features.shape[0], 1), dtype=np.int64)[:, None]
    window_index = assemble_windows(
        index_frames, centres, past_frames=timing.past_frames, future_frames=timing.future_frames
    )[..., 0].astype(np.int64)  # (N, T)
    output_times_s = np.arange(count) / timing.output_frame_rate_hz * speed  # on the clean clip's clock
    targets, ok = interpolate_track(frame_times_s, faps, valid, output_times_s)
    return ClipPairs(
        name=name,
        augmentation=key,
        features=features,
        window_index=window_index,
        centres=centres,
        targets=targets,
        valid=ok,
    )


def select_fap_columns(fap_ids: Sequence[int], wanted: Sequence[int]) -> list[int]:
    """Column indices of `wanted` FAPs in a prepared clip's `fap_ids`; DatasetError naming any missing."""
    position = {int(f): i for i, f in enumerate(fap_ids)}
    missing = [f for f in wanted if f not in position]
    if missing:
        raise DatasetError(f"the prepared data has no FAPs {missing} (it has {sorted(position)}): prepare them first")
    return [position[f] for f in wanted]


def nearest_patterns(targets: np.ndarray, centroids: np.ndarray) -> np.ndarray:
    """(N, K) FAP frames, (P, K) centroids → (N,) int64 index of the nearest centroid (Euclidean, FAP units)."""
    distances = ((targets[:, None, :] - centroids[None, :, :]) ** 2).sum(axis=2)  # (N, P)
    return np.argmin(distances, axis=1)


@dataclass
class PairSet:
    """All pairs of a split, concatenated: windows are gathered per batch as features[window_index[i]]."""

    features: np.ndarray  # (ΣF, D) float32, normalised
    window_index: np.ndarray  # (N, T) int64 into `features`
    targets: np.ndarray  # (N, K) float32 FAP units (valid rows only)
    clip_of_row: np.ndarray  # (N,) int64 index into `clip_names`
    clip_names: list[str]

    def windows(self, rows: np.ndarray) -> np.ndarray:
        return self.features[self.window_index[rows]]  # (B, T, D)


def concatenate_pairs(pairs: Sequence[ClipPairs], normalise: Callable[[np.ndarray], np.ndarray]) -> PairSet:
    """Normalise each clip's frames with `normalise` ((F, D) → (F, D)) and keep only rows with a valid target."""
    features, index, targets, clip_rows, names = [], [], [], [], []
    offset = 0
    for clip_number, pair in enumerate(pairs):
        names.append(f"{pair.name}/{pair.augmentation}")
        if pair.features.shape[0] == 0 or not pair.valid.any():
            continue
        features.append(np.asarray(normalise(pair.features), dtype=np.float32))
        index.append(pair.window_index[pair.valid] + offset)
        targets.append(pair.targets[pair.valid])
        clip_rows.append(np.full(int(pair.valid.sum()), clip_number, dtype=np.int64))
        offset += pair.features.shape[0]
    if not index:
        raise DatasetError("no valid training pairs: every clip was too short or had no tracked face")
    return PairSet(
        features=np.concatenate(features),
        window_index=np.concatenate(index),
        targets=np.concatenate(targets),
        clip_of_row=np.concatenate(clip_rows),
        clip_names=names,
    )


@dataclass
class SequenceSet:
    """Whole clips for sequence-mode training (models/default.py): each clip's normalised frames padded so that the
    window of output frame n starts at padded position `starts[n]`, exactly the runtime's clamped window.

    Padding: the first frame repeated past + margin times, the last frame future + margin times; padded position p
    holds frame clamp(p − past − margin, 0, F − 1), so the window of centre c is positions c + margin … c + margin
    + T − 1 for every c in [−margin, F − 1 + margin].
    """

    sequences: list[np.ndarray]  # per clip (L_i, D) float32 padded normalised frames
    starts: list[np.ndarray]  # per clip (n_i,) int64 window start (padded frame) of each valid output frame
    targets: list[np.ndarray]  # per clip (n_i, K) float32 FAP units


def sequence_set(
    pairs: Sequence[ClipPairs],
    normalise: Callable[[np.ndarray], np.ndarray],
    *,
    past_frames: int,
    future_frames: int,
    margin: int = 8,
    stride: int = 1,
) -> SequenceSet:
    """`stride`: every window start must be a multiple of it (a strided first layer); the margin grows by up to
    stride − 1 frames to make it so, and a DatasetError says when the centres' phases differ."""
    sequences, starts, targets = [], [], []
    for pair in pairs:
        if pair.features.shape[0] == 0 or not pair.valid.any():
            continue
        centres = pair.centres[pair.valid]
        phases = np.unique(centres % stride)
        if len(phases) > 1:
            raise DatasetError(
                f"{pair.name}: output frames fall on feature frames of {len(phases)} phases modulo the model's stride "
                f"{stride}; choose an output rate whose frames are a multiple of {stride} feature hops apart"
            )
        margin = margin + (-(int(phases[0]) + margin)) % stride  # (c + margin) % stride == 0
        last = pair.features.shape[0] - 1
        if centres.min() < -margin or centres.max() > last + margin:
            raise DatasetError(f"{pair.name}: centre frames {centres.min()}..{centres.max()} beyond the padding")
        frames = np.asarray(normalise(pair.features), dtype=np.float32)
        padded = np.concatenate(
            [np.repeat(frames[:1], past_frames + margin, 0), frames, np.repeat(frames[-1:], future_frames + margin, 0)]
        )
        sequences.append(padded)
        starts.append((centres + margin).astype(np.int64))
        targets.append(pair.targets[pair.valid])
    if not sequences:
        raise DatasetError("no valid training clips: every clip was too short or had no tracked face")
    return SequenceSet(sequences=sequences, starts=starts, targets=targets)
