"""Train the issue-9 models (models/phonetic.py): FAPs from GRID s1 video, phone classes from every labelled voice,
closure and rest in the loss.

Data (each utterance × its augmented copies, features cached by dataset.FeatureCache exactly as `train` does):
- GRID s1 clips of a prepared folder: FAP targets from the video (dataset.clip_pairs); phone classes from their
  pocketsphinx alignment (`align --grid`, TSV per clip) where one exists; silences from GRID's own word timings
  (`align/CLIP.align`, units of 1/25000 s) for every clip.
- Train-side synthetic voices (`synthesize`: VOICE/ID.wav + ID.tsv with exact phone times): phone classes; no FAPs.
- Recorded speech without video (the LibriSpeech train speakers, `align --librispeech --splits train`): the same,
  its confident phones only (frames in a gap of the TSV are unknown: no phone loss, no closure or rest pull).

Loss per output frame n (standardised FAP units, like `default`):
- FAP regression on s1 frames with a tracked face, weight 1 + `closure_weight` inside /p b m/ (the tracked lips
  close there; a plain mean squared error smears the short closures away).
- Rest: in a settled silence (≥ `REST_SETTLE_S` after speech ended and ≥ `REST_LEAD_S` before it starts again) the
  lip and jaw FAPs' target is the closed neutral, 0, on every voice.
- Closure on voices without video: inside /p b m/ the predicted mouth opening −(FAP 4 + FAP 5) is pulled to 0.
- Class templates on voices without video, weight `template_weight`: every frame with a known phone class (outside a
  settled silence) is pulled to s1's mean face for that class (`class_templates`: the mean standardised FAPs of the
  s1 train frames of the class). Without it the only face supervision of those voices pulls toward closed, and with
  LibriSpeech they are about 2/3 of the audio: round 3's models (training/reports/evaluation-issue9-ship2-unseen.md)
  learnt to keep the mouth almost shut on every voice without video. The template says how far an open vowel
  opens, as s1 opens it; coarticulation still comes from s1's video.
- Phone-class cross entropy at each of the model's phone offsets, weight `phone_weight`, on every labelled frame.

Outputs in `out`: checkpoint.pt, run.json (read by `export --run` like a `default` run: preset `default`, its
features and contract; `model_config.architecture` names the design), loss.png.
"""

from __future__ import annotations

import math
import time
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
import torch

from speechface_training.atomic import atomic_writer, write_json_atomic
from speechface_training.dataset import (
    DEFAULT_OUTPUT_FAPS,
    Augmentation,
    DatasetError,
    FeatureCache,
    WindowTiming,
    clip_pairs,
    draw_augmentations,
    select_fap_columns,
)
from speechface_training.models.phonetic import (
    BILABIAL_CLASS_NAME,
    CLASS_NAMES,
    PHONE_TO_CLASS,
    PhoneticNet,
    PhoneticNetConfig,
)
from speechface_training.phones.timing import SILENCE, PhoneSegment, read_phone_tsv
from speechface_training.progress import progress_bar, progress_shown
from speechface_training.train import (
    BestEpoch,
    future_frames_for_budget,
    output_statistics,
    pad_sequences,
    run_seconds,
    save_loss_plot,
    split_clips,
    window_timing,
)

LIP_JAW_FAPS = frozenset({3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 16, 17, *range(51, 61)})  # closed neutral = 0
REST_SETTLE_S = 0.150  # issue 9: back to the closed neutral within 150 ms of speech ending
REST_LEAD_S = 0.100  # the lips may part this long before speech starts
GRID_ALIGN_UNITS_PER_S = 25000.0  # GRID .align times
SILENCE_CLASS = CLASS_NAMES.index("silence")
BILABIAL_CLASS = CLASS_NAMES.index(BILABIAL_CLASS_NAME)
UNKNOWN = -1  # phone label of a frame nobody labelled


@dataclass
class PhoneticTrainConfig:
    architecture: str = "trunk"  # models/phonetic.py: "trunk" or "posterior"
    lookahead_budget_s: float = 0.060  # live 0.060, playback up to 0.250
    dilations: tuple[int, ...] = (1, 2, 4)  # the receptive field fixes the window: 2·(1 + 2·sum) frames
    channels: int = 64  # convolution width
    phone_offsets_frames: tuple[int, ...] = (0,)  # phone-head times relative to the output frame, 10 ms frames
    seed: int = 0  # torch, numpy and augmentation seeds
    epochs: int = 12  # maximum epochs
    learning_rate: float = 3e-3  # one-cycle peak, AdamW
    clips_per_batch: int = 16  # utterances per step
    patience_epochs: int = 4  # early stopping on the s1 validation FAP loss
    augmented_copies: int = 1  # perturbed copies per s1 clip besides the clean one
    voice_augmented_copies: int = 2  # perturbed copies per synthetic utterance (speed = vocal-tract length, ...)
    voice_speed_factors: tuple[float, ...] | None = None  # the copies' speed factors (else the draws'), e.g. 1.25
    phone_weight: float = 0.3  # weight of the phone-class cross entropy
    closure_weight: float = 3.0  # extra FAP-loss weight of s1 frames inside /p b m/
    constraint_weight: float = 1.0  # weight of the closure/rest pulls on voices without video
    template_weight: float = 0.0  # weight of the class-template pull on voices without video (module docstring)
    max_clips: int | None = None  # first N s1 train clips only (quick runs)
    max_voice_utterances: int | None = None  # first N utterances of each synthetic voice
    threads: int = 1  # torch intra-op threads
    time_budget_s: float = 1500.0  # seconds of epochs before stopping (best epoch kept)
    extra: dict[str, Any] = field(default_factory=dict)


@dataclass
class Utterance:
    """One utterance under one augmentation, its output frames labelled."""

    name: str
    voice: str  # "grid-s1" or the synthetic voice
    features: np.ndarray  # (F, D) float32 raw features
    centres: np.ndarray  # (N,) int64 centre feature frame of each output frame
    targets: np.ndarray  # (N, K) float32 FAP units; NaN where no tracked face
    fap_valid: np.ndarray  # (N,) bool
    phones: np.ndarray  # (N, O) int64 class per phone offset, UNKNOWN where unlabelled
    rest: np.ndarray  # (N,) bool: settled silence
    clean: bool


def _segment_arrays(segments: list[PhoneSegment]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    starts = np.array([s.start_s for s in segments])
    ends = np.array([s.end_s for s in segments])
    classes = np.array([PHONE_TO_CLASS.get(s.phone, UNKNOWN) for s in segments], dtype=np.int64)
    return starts, ends, classes


def classes_at(segments: list[PhoneSegment] | None, times_s: np.ndarray) -> np.ndarray:
    """(N,) phone class at each time (UNKNOWN outside every segment, in a gap or without segments)."""
    out = np.full(times_s.shape, UNKNOWN, dtype=np.int64)
    if not segments:
        return out
    starts, ends, classes = _segment_arrays(segments)
    index = np.searchsorted(ends, times_s, side="right")
    inside = index < len(ends)
    inside[inside] &= starts[index[inside]] <= times_s[inside]
    out[inside] = classes[index[inside]]
    return out


def settled_silence(silences: list[tuple[float, float]], speech_span: tuple[float, float] | None,
                    times_s: np.ndarray) -> np.ndarray:  # fmt: skip
    """(N,) True where a time is in a silence, ≥ REST_SETTLE_S after the speech before it ended (if any) and
    ≥ REST_LEAD_S before the speech after it starts (if any)."""
    out = np.zeros(times_s.shape, dtype=bool)
    for start, end in silences:
        low = start + REST_SETTLE_S if speech_span and start >= speech_span[0] else start
        high = end - REST_LEAD_S if speech_span and end <= speech_span[1] else end
        out |= (times_s >= low) & (times_s < high)
    return out


def _rest_from_segments(segments: list[PhoneSegment], times_s: np.ndarray) -> np.ndarray:
    speech = [s for s in segments if s.phone != SILENCE]
    if not speech:
        return np.ones(times_s.shape, dtype=bool)
    span = (speech[0].start_s, speech[-1].end_s)
    return settled_silence([(s.start_s, s.end_s) for s in segments if s.phone == SILENCE], span, times_s)


def grid_silences(align_path: Path) -> tuple[list[tuple[float, float]], tuple[float, float] | None]:
    """GRID's own word timings: (silence spans in s, (first word start, last word end) or None)."""
    silences, words = [], []
    for line in align_path.read_text(encoding="utf-8").splitlines():
        parts = line.split()
        if len(parts) != 3:
            continue
        span = (float(parts[0]) / GRID_ALIGN_UNITS_PER_S, float(parts[1]) / GRID_ALIGN_UNITS_PER_S)
        (silences if parts[2].lower() in ("sil", "sp") else words).append(span)
    return silences, ((words[0][0], words[-1][1]) if words else None)


def _labels(times_s: np.ndarray, offsets_s: np.ndarray, segments: list[PhoneSegment] | None) -> np.ndarray:
    """(N, O) class at t_n + offset for each offset."""
    return np.stack([classes_at(segments, times_s + offset) for offset in offsets_s], axis=1)


def load_utterances(
    config: PhoneticTrainConfig,
    *,
    entries: list[dict],
    prepared_dir: Path,
    alignments_dir: Path | None,
    grid_align_dir: Path | None,
    voices: dict[str, list[tuple[Path, list[PhoneSegment]]]],
    fap_ids: list[int],
    timing: WindowTiming,
    augmentations: list[Augmentation],
    voice_augmentations: list[Augmentation],
    extract,
    cache: FeatureCache,
    description: str,
) -> list[Utterance]:
    """s1 clips of `entries` (each × `augmentations`) and synthetic utterances of `voices` (× `voice_augmentations`)."""
    import soundfile

    from speechface_training.video import load_prepared_clip

    hop_s = timing.hop_samples / timing.sample_rate_hz
    offsets_s = np.array(config.phone_offsets_frames, dtype=np.float64) * hop_s
    utterances: list[Utterance] = []
    for entry in progress_bar(entries, desc=f"{description}: GRID s1", unit="clip"):
        clip = load_prepared_clip(prepared_dir / entry["npz"], split=entry.get("split"))
        columns = select_fap_columns(clip.fap_ids.tolist(), fap_ids)
        samples, rate = clip.load_audio()
        tsv = alignments_dir / f"{clip.name}.tsv" if alignments_dir else None
        segments = read_phone_tsv(tsv) if tsv is not None and tsv.is_file() else None
        grid_align = grid_align_dir / f"{clip.name}.align" if grid_align_dir else None
        for augmentation in augmentations:
            pairs = clip_pairs(name=clip.name, samples=samples, audio_rate_hz=rate, frame_times_s=clip.frame_times_s,
                               faps=clip.faps[:, columns], valid=clip.valid, timing=timing,
                               augmentation=augmentation, extract=extract, cache=cache)  # fmt: skip
            speed = augmentation.read_rate_hz(rate) / rate
            times_s = np.arange(len(pairs.centres)) / timing.output_frame_rate_hz * speed  # the clean clip's clock
            if segments is not None:
                rest = _rest_from_segments(segments, times_s)
            elif grid_align is not None and grid_align.is_file():
                rest = settled_silence(*grid_silences(grid_align), times_s)
            else:
                rest = np.zeros(times_s.shape, dtype=bool)
            utterances.append(Utterance(clip.name, "grid-s1", pairs.features, pairs.centres, pairs.targets,
                                        pairs.valid, _labels(times_s, offsets_s * speed, segments), rest,
                                        augmentation.key() == "clean"))  # fmt: skip
    from speechface_training.runtime import centre_feature_frames, output_frame_count, resample

    for voice, corpus in voices.items():
        for wav_path, segments in progress_bar(corpus, desc=f"{description}: {voice}", unit="utterance"):
            samples, rate = soundfile.read(str(wav_path), dtype="float64", always_2d=False)
            for augmentation in voice_augmentations:

                def compute(augmentation=augmentation, samples=samples, rate=rate) -> np.ndarray:
                    perturbed, read_rate_hz = augmentation.apply(samples, rate)
                    return extract(resample(perturbed, read_rate_hz, timing.sample_rate_hz))

                features = cache.get(f"{voice}-{wav_path.stem}", augmentation.key(), compute)
                speed = augmentation.read_rate_hz(rate) / rate
                sample_count = int(np.ceil(len(samples) * timing.sample_rate_hz / (rate * speed)))
                count = output_frame_count(
                    sample_count,
                    sample_rate_hz=timing.sample_rate_hz,
                    frame_rate_hz=timing.output_frame_rate_hz,
                    feature_frames=len(features),
                )
                centres = centre_feature_frames(count, frame_rate_hz=timing.output_frame_rate_hz,
                                                sample_rate_hz=timing.sample_rate_hz, window=timing.window_samples,
                                                hop=timing.hop_samples)  # fmt: skip
                times_s = np.arange(count) / timing.output_frame_rate_hz * speed
                utterances.append(Utterance(
                    wav_path.stem, voice, features, centres, np.full((count, len(fap_ids)), np.nan, np.float32),
                    np.zeros(count, dtype=bool), _labels(times_s, offsets_s * speed, segments),
                    _rest_from_segments(segments, times_s), augmentation.key() == "clean",
                ))  # fmt: skip
    return utterances


@dataclass
class Batchable:
    """One utterance padded for sequence-mode training (dataset.SequenceSet's padding)."""

    frames: np.ndarray  # (L, D) float32 padded normalised frames
    starts: np.ndarray  # (N,) int64 window start of each output frame (a multiple of the stride)
    utterance: Utterance


def to_batchable(utterance: Utterance, normalise, *, past: int, future: int, stride: int, margin: int = 8) -> Batchable:
    centres = utterance.centres
    phases = np.unique(centres % stride)
    if len(phases) > 1:
        raise DatasetError(f"{utterance.name}: output frames on {len(phases)} phases modulo the stride {stride}")
    margin = margin + (-(int(phases[0]) + margin)) % stride
    frames = np.asarray(normalise(utterance.features), dtype=np.float32)
    padded = np.concatenate(
        [np.repeat(frames[:1], past + margin, 0), frames, np.repeat(frames[-1:], future + margin, 0)]
    )
    return Batchable(padded, (centres + margin).astype(np.int64), utterance)


@dataclass
class BatchLoss:
    total: torch.Tensor
    fap: float
    phone: float
    constraint: float
    template: float
    frames: int


def batch_loss(
    model: PhoneticNet,
    items: list[Batchable],
    *,
    mean: np.ndarray,
    std: np.ndarray,
    lip_columns: np.ndarray,
    opening_columns: tuple[int, int],
    config: PhoneticTrainConfig,
    templates: np.ndarray | None = None,
) -> BatchLoss:
    """The training loss of a batch of utterances (module docstring); `mean`/`std` (K,) standardise the FAPs;
    `templates` (classes, K) standardised FAPs of each phone class, NaN rows where s1 has none (class_templates)."""
    stride = model.config.input_stride
    hidden = model.trunk(pad_sequences([item.frames for item in items]))  # (B, C, P)
    gathered = torch.cat([hidden[b, :, torch.from_numpy(item.starts // stride)].T for b, item in enumerate(items)])
    predicted, logits = model.heads(gathered)  # (n, K), (n, O, classes)
    u = [item.utterance for item in items]
    targets = np.concatenate([x.targets for x in u])  # (n, K) FAP units, NaN where none
    fap_valid = np.concatenate([x.fap_valid for x in u])
    phones = np.concatenate([x.phones for x in u])  # (n, O)
    rest = np.concatenate([x.rest for x in u])
    classes = phones[:, list(model.config.phone_offsets_frames).index(0)]  # (n,) the output frame's own class
    bilabial = classes == BILABIAL_CLASS
    standard = (np.nan_to_num(targets) - mean) / std  # (n, K)
    closed = -mean / std  # (K,) the closed neutral, standardised
    standard[np.ix_(rest, lip_columns)] = closed[lip_columns]  # rest overrides the tracked lips
    weight = fap_valid * (1.0 + config.closure_weight * bilabial)
    t_standard = torch.from_numpy(standard).float()
    t_weight = torch.from_numpy(weight).float()
    per_frame = torch.mean((predicted - t_standard) ** 2, dim=1)  # (n,)
    fap_loss = torch.sum(per_frame * t_weight) / max(float(weight.sum()), 1.0)
    # voices without video: rest → closed neutral on lips and jaw; /p b m/ → mouth opening 0
    no_video = torch.from_numpy(~fap_valid)
    rest_rows = torch.from_numpy(rest & ~fap_valid)
    t_lips = torch.from_numpy(lip_columns)
    rest_loss = ((predicted[rest_rows][:, t_lips] - torch.from_numpy(closed[lip_columns]).float()) ** 2).mean(dim=1)
    a, b = opening_columns
    opening = -(predicted[:, a] * float(std[a]) + float(mean[a]) + predicted[:, b] * float(std[b]) + float(mean[b]))
    opening_scale = float(np.hypot(std[a], std[b]))
    closure_rows = torch.from_numpy(bilabial) & no_video
    closure_loss = (opening[closure_rows] / opening_scale) ** 2
    count = int(rest_rows.sum()) + int(closure_rows.sum())
    constraint = (rest_loss.sum() + closure_loss.sum()) / max(count, 1)
    labels = torch.from_numpy(phones.reshape(-1))
    labelled = labels != UNKNOWN
    phone_loss = (
        torch.nn.functional.cross_entropy(logits.reshape(-1, logits.shape[-1])[labelled], labels[labelled])
        if bool(labelled.any())
        else torch.zeros(())
    )
    template_loss = torch.zeros(())
    if templates is not None and config.template_weight > 0:
        known = classes != UNKNOWN
        known[known] = ~np.isnan(templates[classes[known], 0])
        rows = known & ~fap_valid & ~rest
        if rows.any():
            target = torch.from_numpy(templates[classes[rows]]).float()  # (r, K)
            template_loss = torch.mean((predicted[torch.from_numpy(rows)] - target) ** 2, dim=1).mean()
    total = (fap_loss + config.phone_weight * phone_loss + config.constraint_weight * constraint
             + config.template_weight * template_loss)  # fmt: skip
    return BatchLoss(total, float(fap_loss.detach()), float(phone_loss.detach()), float(constraint.detach()),
                     float(template_loss.detach()), int(fap_valid.sum()))  # fmt: skip


def class_templates(utterances: list[Utterance], mean: np.ndarray, std: np.ndarray, offset_column: int) -> np.ndarray:
    """(classes, K) mean standardised FAPs of the clean s1 frames of each phone class (at the phone offset column
    `offset_column`, the output frame's), NaN rows for a class s1 never shows; `mean`/`std` (K,) FAP units."""
    templates = np.full((len(CLASS_NAMES), len(mean)), np.nan)
    s1 = [u for u in utterances if u.voice == "grid-s1" and u.clean]
    if not s1:
        return templates
    targets = np.concatenate([u.targets for u in s1])  # (n, K) FAP units
    valid = np.concatenate([u.fap_valid for u in s1])
    classes = np.concatenate([u.phones[:, offset_column] for u in s1])
    for index in range(len(CLASS_NAMES)):
        rows = valid & (classes == index)
        if rows.any():
            templates[index] = (targets[rows].mean(axis=0) - mean) / std
    return templates


def phone_accuracy(model: PhoneticNet, items: list[Batchable]) -> float | None:
    """Share of labelled frames (offset 0) whose most likely class is right."""
    right = total = 0
    stride = model.config.input_stride
    column = list(model.config.phone_offsets_frames).index(0)
    with torch.no_grad():
        for start in range(0, len(items), 32):
            part = items[start : start + 32]
            hidden = model.trunk(pad_sequences([item.frames for item in part]))
            gathered = torch.cat([hidden[b, :, torch.from_numpy(i.starts // stride)].T for b, i in enumerate(part)])
            _, logits = model.heads(gathered)
            labels = np.concatenate([i.utterance.phones[:, column] for i in part])
            guess = logits[:, column].argmax(dim=1).numpy()
            right += int(((guess == labels) & (labels != UNKNOWN)).sum())
            total += int((labels != UNKNOWN).sum())
    return right / total if total else None


def voice_augmentations_of(config: PhoneticTrainConfig) -> list[Augmentation]:
    """The clean take and the perturbed copies of every utterance without video (seeded draws; with
    `voice_speed_factors`, each copy's speed factor replaced, its other perturbations as drawn)."""
    drawn = draw_augmentations(config.voice_augmented_copies, seed=config.seed + 7)
    if config.voice_speed_factors is not None:
        if len(config.voice_speed_factors) != len(drawn):
            raise DatasetError(f"{len(config.voice_speed_factors)} voice speed factors for {len(drawn)} voice "
                               "copies (--voice-augmented-copies): give one a copy")  # fmt: skip
        drawn = [replace(a, speed_factor=speed) for a, speed in zip(drawn, config.voice_speed_factors, strict=True)]
    return [Augmentation(), *drawn]


def train_phonetic(
    config: PhoneticTrainConfig,
    prepared_dir: Path,
    out_dir: Path,
    *,
    alignments_dir: Path | None,
    grid_align_dir: Path | None,
    voices_dir: Path,
    voices: list[str],
    cache_dir: Path | None = None,
    recorded: dict[str, list[tuple[Path, list[PhoneSegment]]]] | None = None,
) -> dict:
    """One training run; writes checkpoint.pt, run.json and loss.png into `out_dir`, returns run.json's dict.

    `recorded`: corpora of recorded speech with phones (name → (audio path, phones)), e.g. the LibriSpeech train
    speakers (phones/corpora.librispeech_train_corpus): used as the synthetic voices are, without a per-voice cap."""
    from speechface_training import features as features_package
    from speechface_training.features.config import feature_lookahead_seconds, feature_names, preset_config
    from speechface_training.phones.festival import load_voice_corpus
    from speechface_training.video import read_manifest

    torch.set_num_threads(config.threads)
    torch.manual_seed(config.seed)
    started = time.monotonic()
    prepared_dir, out_dir = Path(prepared_dir), Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    manifest = read_manifest(prepared_dir)
    train_entries, val_entries = split_clips(manifest, config.max_clips)
    feature_config = preset_config("default")
    features_json = feature_config.to_dict()
    feature_lookahead_s = feature_lookahead_seconds(feature_config)
    future = future_frames_for_budget(features_json, feature_lookahead_s, config.lookahead_budget_s)
    receptive = 2 * (1 + 2 * sum(config.dilations))
    past = receptive - 1 - future
    if past < 1:
        raise DatasetError(f"dilations {config.dilations} see {receptive} frames: too few for {future} future frames")
    timing = window_timing(features_json, past_frames=past, future_frames=future, output_frame_rate_hz=25.0)
    offsets = tuple(o for o in config.phone_offsets_frames if -past <= o <= future)
    if 0 not in offsets:
        raise DatasetError(f"phone offsets {config.phone_offsets_frames} must include 0 (the output frame)")
    config.phone_offsets_frames = offsets
    available = set(int(f) for f in manifest["fap_ids"])
    fap_ids = [f for f in DEFAULT_OUTPUT_FAPS if f in available]

    def extract(samples: np.ndarray) -> np.ndarray:
        return features_package.extract_features_at_rate(samples, feature_config)

    cache = FeatureCache(cache_dir or prepared_dir.parent / "cache", features_json)
    augmentations = [Augmentation(), *draw_augmentations(config.augmented_copies, seed=config.seed + 1)]
    voice_augmentations = voice_augmentations_of(config)
    corpora = {v: load_voice_corpus(voices_dir, v)[: config.max_voice_utterances] for v in voices}
    corpora.update(recorded or {})
    for voice, corpus in corpora.items():
        if not corpus:
            raise DatasetError(f"no synthesised utterances of {voice} in {voices_dir}: run `synthesize` first")
    val_corpora = {v: c[: max(1, len(c) // 10)] for v, c in corpora.items()}  # first tenth: validation
    train_corpora = {v: c[max(1, len(c) // 10) :] for v, c in corpora.items()}
    common = dict(prepared_dir=prepared_dir, alignments_dir=alignments_dir, grid_align_dir=grid_align_dir,
                  fap_ids=fap_ids, timing=timing, extract=extract, cache=cache)  # fmt: skip
    train_utts = load_utterances(config, entries=train_entries, voices=train_corpora, augmentations=augmentations,
                                 voice_augmentations=voice_augmentations, description="train", **common)  # fmt: skip
    val_utts = load_utterances(config, entries=val_entries, voices=val_corpora, augmentations=[Augmentation()],
                               voice_augmentations=[Augmentation()], description="val", **common)  # fmt: skip
    feature_seconds = time.monotonic() - started

    clean = [u.features for u in train_utts if u.clean]
    feature_mean, feature_std = features_package.feature_statistics(clean)
    feature_std = np.maximum(feature_std, feature_config.normalization.stdFloor)
    normalization = {"kind": "causal", "mean": feature_mean.tolist(), "std": feature_std.tolist()}

    def normalise(frames: np.ndarray) -> np.ndarray:  # exactly the runtime's normalisation
        return features_package.causal_normalize(frames, feature_config, prior_mean=feature_mean,
                                                 prior_std=feature_std)[0]  # fmt: skip

    all_targets = np.concatenate([u.targets[u.fap_valid] for u in train_utts if u.voice == "grid-s1"])
    mean, std = output_statistics(all_targets)  # (K,), (K,) FAP units
    net_config = PhoneticNetConfig(architecture=config.architecture, past_frames=past, future_frames=future,
                                   feature_dimension=len(feature_mean), output_dimension=len(fap_ids),
                                   channels=config.channels, dilations=tuple(config.dilations),
                                   phone_offsets_frames=offsets)  # fmt: skip
    model = PhoneticNet(net_config)
    model.set_output_statistics(torch.from_numpy(mean).float(), torch.from_numpy(std).float())
    windows = dict(past=past, future=future, stride=net_config.input_stride)
    train_items = [to_batchable(u, normalise, **windows) for u in train_utts if len(u.centres)]
    val_items = [to_batchable(u, normalise, **windows) for u in val_utts if len(u.centres)]
    val_s1 = [i for i in val_items if i.utterance.voice == "grid-s1"]
    val_voices = [i for i in val_items if i.utterance.voice != "grid-s1"]
    lip_columns = np.array([k for k, f in enumerate(fap_ids) if f in LIP_JAW_FAPS], dtype=np.int64)
    opening_columns = (fap_ids.index(4), fap_ids.index(5))
    templates = class_templates(train_utts, mean, std, offset_column=offsets.index(0))
    template_opening = {  # FAP units: −(FAP 4 + FAP 5) of each class's s1 template
        name: float(-(templates[i, a] * std[a] + mean[a] + templates[i, b] * std[b] + mean[b]))
        for i, name in enumerate(CLASS_NAMES)
        for a, b in [opening_columns]
        if not np.isnan(templates[i, 0])
    }
    print("class templates, mouth opening in FAP units: "
          + ", ".join(f"{k} {v:.0f}" for k, v in template_opening.items()), flush=True)  # fmt: skip
    loss_args = dict(mean=mean, std=std, lip_columns=lip_columns, opening_columns=opening_columns, config=config,
                     templates=templates)  # fmt: skip

    optimiser = torch.optim.AdamW(model.parameters(), lr=config.learning_rate, weight_decay=1e-2)
    steps = config.epochs * math.ceil(len(train_items) / config.clips_per_batch)
    scheduler = torch.optim.lr_scheduler.OneCycleLR(optimiser, max_lr=config.learning_rate, total_steps=steps)
    rng = np.random.default_rng(config.seed)

    def validation_loss(items: list[Batchable]) -> float:
        model.eval()
        with torch.no_grad():
            parts = [batch_loss(model, items[s : s + 32], **loss_args) for s in range(0, len(items), 32)]
        return float(np.average([p.fap for p in parts], weights=[max(p.frames, 1) for p in parts]))

    history = []
    training_started = time.monotonic()
    tracker = BestEpoch(model, patience_epochs=config.patience_epochs, time_budget_s=config.time_budget_s)
    progress = progress_bar(range(1, config.epochs + 1), desc=f"{config.architecture} epochs", unit="epoch")
    for epoch in progress:
        model.train()
        sums = np.zeros(4)
        order = rng.permutation(len(train_items))
        batches = [order[s : s + config.clips_per_batch] for s in range(0, len(order), config.clips_per_batch)]
        for rows in batches:
            loss = batch_loss(model, [train_items[i] for i in rows], **loss_args)
            optimiser.zero_grad()
            loss.total.backward()
            optimiser.step()
            scheduler.step()
            sums += (loss.fap, loss.phone, loss.constraint, loss.template)
        sums /= max(len(batches), 1)
        val_loss = validation_loss(val_s1)
        model.eval()
        accuracy = phone_accuracy(model, val_voices)
        history.append({"epoch": epoch, "train_loss": float(sums[0]), "val_loss": val_loss,
                        "train_phone_loss": float(sums[1]), "train_constraint_loss": float(sums[2]),
                        "train_template_loss": float(sums[3]),
                        "val_voice_phone_accuracy": accuracy})  # fmt: skip
        postfix = dict(train=f"{sums[0]:.3f}", val=f"{val_loss:.3f}", phone=f"{sums[1]:.2f}",
                       acc="–" if accuracy is None else f"{accuracy:.2f}")  # fmt: skip
        progress.set_postfix(**postfix)
        if not progress_shown():  # a log file: one line an epoch instead of the bar
            elapsed_s = time.monotonic() - training_started
            print(f"{config.architecture} epoch {epoch}/{config.epochs} ({elapsed_s:.0f} s): "
                  + ", ".join(f"{k} {v}" for k, v in postfix.items()), flush=True)  # fmt: skip
        if tracker.update(val_loss):
            break
    tracker.restore_best()
    model.eval()
    training_seconds = time.monotonic() - training_started
    with atomic_writer(out_dir / "checkpoint.pt") as handle:
        torch.save(model.state_dict(), handle)
    save_loss_plot(history, out_dir / "loss.png", f"{config.architecture}: s1 FAP loss (standardised)")
    s1_train = sum(1 for u in train_utts if u.voice == "grid-s1" and u.clean)
    metrics = {
        "val_standardised_mse": tracker.best,
        "val_voice_phone_accuracy": phone_accuracy(model, val_voices),
        "val_s1_phone_accuracy": phone_accuracy(model, val_s1),
        "stopped_by": tracker.stopped_by,
        "epochs": len(history),
    }
    run = {
        "preset": "default",
        "architecture": config.architecture,
        "data_name": config.extra.get("data_name") or prepared_dir.name,
        "config": asdict(config),
        "model_config": asdict(net_config),
        "features": features_json,
        "feature_lookahead_s": feature_lookahead_s,
        "feature_names": feature_names(feature_config),
        "normalization": normalization,
        "timing": asdict(timing),
        "output_faps": fap_ids,
        "patterns": None,
        "smoothing_frames": 1,
        "phone_classes": list(CLASS_NAMES),
        "class_template_opening": template_opening,  # classes s1 shows only
        "data": {
            "prepared": str(prepared_dir),
            "train_clips": s1_train,
            "val_clips": len(val_entries),
            "aligned_train_clips": sum(
                1 for u in train_utts if u.voice == "grid-s1" and u.clean and (u.phones != UNKNOWN).any()
            ),
            "voices": {v: len(c) for v, c in train_corpora.items()},
            "augmented_copies": config.augmented_copies,
            "voice_augmented_copies": config.voice_augmented_copies,
        },
        "history": history,
        "metrics": metrics,
        "seconds": run_seconds(started, feature_seconds=feature_seconds, training_seconds=training_seconds),
    }
    write_json_atomic(out_dir / "run.json", run, indent=2)  # written last: a run.json means a finished run
    return run
