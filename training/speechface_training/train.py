"""Train the `paper` or `default` speech-to-FAP network on a prepared dataset.

`paper` (Chen et al. 2003, section 3.2): the 108-80-5 sigmoid BP network on 6-frame windows (3 past, the centre,
2 future) of the `paper` features, targets at 15 fps: the 5-bit binary code of the ISODATA pattern nearest to each
frame's FAPs (the pattern book from `cluster`). Trained by back-propagation of the squared error E = ½Σ(t − o)²,
plain SGD (no momentum) with the paper's learning rate 0.001 applied per sample: the loss is summed over a
mini-batch, so one batch step equals the batch's online steps to first order; batches of 256 keep an epoch cheap.
"Network error 0.001" became a stopping threshold on the training mean squared error per output bit (not reached
on real data: the patterns are not a function of the audio), with early stopping on the validation squared error
(patience 20 epochs, best epoch kept) as the practical stop, a maximum of 300 epochs and a time budget.

`default`: strided, dilated 1-D convolutions (models/default.py) over 30 frames (25 past, 4 future: 52.5 ms of
look-ahead) of the `default` features, causally normalised per utterance, regressing continuous FAPs at 25 fps (lips,
jaw, brows, eyelids, head), trained on clean plus augmented copies of every clip (dataset.Augmentation) with AdamW
(one-cycle schedule), whole clips per batch, and early stopping on the clean validation loss.

Outputs in `--out`: `checkpoint.pt` (torch state dict, Python only), `run.json` (configuration, feature config,
normalisation, history, validation metrics), `loss.png` (loss curves).
"""

from __future__ import annotations

import json
import math
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import torch

from speechface_training.atomic import atomic_writer, write_json_atomic
from speechface_training.dataset import (
    DEFAULT_OUTPUT_FAPS,
    Augmentation,
    ClipPairs,
    DatasetError,
    FeatureCache,
    PairSet,
    SequenceSet,
    WindowTiming,
    clip_pairs,
    concatenate_pairs,
    draw_augmentations,
    nearest_patterns,
    select_fap_columns,
    sequence_set,
)
from speechface_training.decode import Smoothing, decode_patterns, smooth_frames
from speechface_training.models import DefaultNet, DefaultNetConfig, PaperNet, PaperNetConfig, bits_for_patterns
from speechface_training.models.paper import pattern_codes
from speechface_training.progress import progress_bar

LOOKAHEAD_BUDGET_S = 0.060  # the default model's total look-ahead budget


@dataclass
class TrainConfig:
    preset: str  # "paper" or "default"
    seed: int = 0  # torch, numpy and augmentation seeds
    max_epochs: int = 0  # 0 = the preset's default (paper 300, default 40)
    batch_size: int = 0  # 0 = the preset's default (paper 32, default 256)
    learning_rate: float = 0.0  # 0 = the preset's default (paper 0.001 per sample, default 2e-3)
    patience_epochs: int = 0  # early stopping: epochs without a better validation loss; 0 = preset default
    error_goal: float = 0.001  # paper: stop once the training MSE per output is ≤ this (the paper's "网络误差")
    augmented_copies: int = 2  # default: perturbed copies per training clip besides the clean one
    max_clips: int | None = None  # use only the first N train (and N val) clips: for smoke tests
    threads: int = 1  # torch intra-op threads: 1, since on a shared, loaded CPU more threads wait on each other
    time_budget_s: float = 1800.0  # stop training (keeping the best epoch) after this many seconds of epochs
    past_frames: int = 0  # 0 = preset default (paper 3, default 24)
    output_frame_rate_hz: float = 0.0  # 0 = preset default (paper 15, default 25)
    smoothing_frames: int = 0  # moving-average width at the output rate; 0 = preset default (paper 3, default 1)
    extra: dict[str, Any] = field(default_factory=dict)


PRESET_DEFAULTS: dict[str, dict[str, Any]] = {
    "paper": dict(
        max_epochs=300, batch_size=256, learning_rate=0.001, patience_epochs=20, past_frames=3,
        output_frame_rate_hz=15.0, smoothing_frames=3, future_frames=2,
    ),
    "default": dict(
        max_epochs=30, batch_size=16, learning_rate=3e-3, patience_epochs=6, past_frames=None,
        output_frame_rate_hz=25.0, smoothing_frames=1, future_frames=None,
    ),
}  # fmt: skip


def resolved(config: TrainConfig, name: str) -> Any:
    value = getattr(config, name)
    return value if value else PRESET_DEFAULTS[config.preset][name]


def seed_everything(seed: int) -> None:
    torch.manual_seed(seed)


def load_pattern_book(path: Path) -> tuple[list[int], np.ndarray]:
    """The pattern book written by `cluster`: (FAP numbers (K,), centroids (P, K) in FAP units)."""
    if not Path(path).is_file():
        raise DatasetError(f"no pattern book at {path}: run `python -m speechface_training cluster` first")
    book = json.loads(Path(path).read_text(encoding="utf-8"))
    faps = book.get("faps", book.get("fap_ids"))
    centroids = book.get("centroids", book.get("centres", book.get("centers")))
    if faps is None or centroids is None:
        raise DatasetError(f"{path} has no 'faps' and 'centroids': is it a pattern book from `cluster`?")
    return [int(f) for f in faps], np.asarray(centroids, dtype=np.float64)


def future_frames_for_budget(features_json: dict, feature_lookahead_s: float, budget_s: float) -> int:
    """The most future frames whose look-ahead (future·hop + window/2 + the features' own) fits the budget."""
    rate = float(features_json["sampleRateHz"])
    window, hop = int(features_json["windowLengthSamples"]), int(features_json["hopLengthSamples"])
    spare_s = budget_s - window / 2 / rate - feature_lookahead_s
    if spare_s < 0:
        raise DatasetError(f"the feature window alone needs {window / 2 / rate + feature_lookahead_s:.3f} s > budget")
    return int(math.floor(spare_s * rate / hop + 1e-9))


def split_clips(manifest: dict, max_clips: int | None) -> tuple[list[dict], list[dict]]:
    """Train and validation clip entries: the manifest's splits, or a fixed 90/10 split by name hash without them."""
    clips = manifest["clips"]
    if any(c.get("split") for c in clips):
        train = [c for c in clips if c.get("split") == "train"]
        val = [c for c in clips if c.get("split") == "val"]
    else:
        import zlib

        val = [c for c in clips if zlib.crc32(c["name"].encode()) % 10 == 0]
        train = [c for c in clips if zlib.crc32(c["name"].encode()) % 10 != 0]
    if max_clips is not None:
        train, val = train[:max_clips], val[: max(1, max_clips // 4)]
    if not train or not val:
        raise DatasetError(f"need train and validation clips; have {len(train)} train and {len(val)} val")
    return train, val


def build_pairs(
    entries: list[dict],
    prepared_dir: Path,
    *,
    fap_ids: list[int],
    timing: WindowTiming,
    augmentations: list[Augmentation],
    extract,
    cache: FeatureCache,
    description: str,
) -> list[ClipPairs]:
    from speechface_training.video import load_prepared_clip

    pairs = []
    for entry in progress_bar(entries, desc=description, unit="clip"):
        clip = load_prepared_clip(prepared_dir / entry["npz"], split=entry.get("split"))
        columns = select_fap_columns(clip.fap_ids.tolist(), fap_ids)
        samples, rate = clip.load_audio()
        for augmentation in augmentations:
            pairs.append(
                clip_pairs(
                    name=clip.name,
                    samples=samples,
                    audio_rate_hz=rate,
                    frame_times_s=clip.frame_times_s,
                    faps=clip.faps[:, columns],
                    valid=clip.valid,
                    timing=timing,
                    augmentation=augmentation,
                    extract=extract,
                    cache=cache,
                )
            )
    return pairs


def batches(count: int, batch_size: int, rng: np.random.Generator | None):
    order = rng.permutation(count) if rng is not None else np.arange(count)
    for start in range(0, count, batch_size):
        yield order[start : start + batch_size]


def save_loss_plot(history: list[dict], path: Path, title: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    epochs = [h["epoch"] for h in history]
    figure, axis = plt.subplots(figsize=(6, 4))
    axis.plot(epochs, [h["train_loss"] for h in history], label="train")
    axis.plot(epochs, [h["val_loss"] for h in history], label="validation")
    axis.set_xlabel("epoch")
    axis.set_ylabel("loss")
    axis.set_yscale("log")
    axis.set_title(title)
    axis.legend()
    figure.tight_layout()
    with atomic_writer(path) as handle:
        figure.savefig(handle, dpi=100, format="png")
    plt.close(figure)


class BestEpoch:
    """Early stopping on a validation loss, as every trainer here does it: keeps the best epoch's weights and says
    when to stop (no better validation loss for `patience_epochs` epochs, or more than `time_budget_s` of epochs
    spent since it was made). `stopped_by` names why: "maximum epochs" until `update` says stop."""

    def __init__(self, model: torch.nn.Module, *, patience_epochs: int, time_budget_s: float) -> None:
        self.model = model
        self.patience_epochs = patience_epochs
        self.time_budget_s = time_budget_s
        self.best = math.inf
        self.stale = 0
        self.stopped_by = "maximum epochs"
        self._best_state: dict | None = None
        self._started = time.monotonic()

    def update(self, val_loss: float) -> bool:
        """Record one epoch's validation loss (keeping the weights if it is the best yet); True: stop now."""
        if val_loss < self.best - 1e-6:
            self.best, self.stale = val_loss, 0
            self._best_state = {k: v.clone() for k, v in self.model.state_dict().items()}
        else:
            self.stale += 1
        if self.stale >= self.patience_epochs:
            self.stopped_by = "early stopping on validation"
        elif time.monotonic() - self._started > self.time_budget_s:
            self.stopped_by = "time budget"
        else:
            return False
        return True

    def restore_best(self) -> None:
        """Put the best epoch's weights back into the model."""
        if self._best_state is None:
            raise DatasetError("no epoch finished with a finite validation loss: check the validation clips")
        self.model.load_state_dict(self._best_state)


def output_statistics(targets: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(N, K) training targets in FAP units → the (K,) mean and std the model learns standardised against; the std
    has a floor of 1e-3 (a FAP that never moves)."""
    return targets.mean(axis=0), np.maximum(targets.std(axis=0), 1e-3)


def window_timing(features_json: dict, *, past_frames: int, future_frames: int,
                  output_frame_rate_hz: float) -> WindowTiming:  # fmt: skip
    """The windows of a feature configuration (its JSON): rate, window and hop in samples, past/future frames."""
    return WindowTiming(
        sample_rate_hz=float(features_json["sampleRateHz"]),
        window_samples=int(features_json["windowLengthSamples"]),
        hop_samples=int(features_json["hopLengthSamples"]),
        past_frames=past_frames,
        future_frames=future_frames,
        output_frame_rate_hz=output_frame_rate_hz,
    )


def run_seconds(started: float, *, feature_seconds: float, training_seconds: float) -> dict:
    """run.json's "seconds": features, epochs, and all since `started` (time.monotonic()), to 0.1 s."""
    total = time.monotonic() - started
    return {"features": round(feature_seconds, 1), "training": round(training_seconds, 1), "total": round(total, 1)}


def _per_clip_rmse(truth: np.ndarray, estimate: np.ndarray, clip_of_row: np.ndarray) -> float:
    """Mean over FAPs of the RMSE (FAP units), frames pooled over clips."""
    del clip_of_row
    return float(np.mean(np.sqrt(np.mean((truth - estimate) ** 2, axis=0))))


def train_paper(config: TrainConfig, train_set: PairSet, val_set: PairSet, centroids: np.ndarray, out_dir: Path):
    """The paper's BP training; returns (model, history, validation metrics)."""
    bits = bits_for_patterns(centroids.shape[0])
    window_frames = train_set.window_index.shape[1]
    model = PaperNet(PaperNetConfig(context_frames=window_frames, feature_dimension=train_set.features.shape[1],
                                    output_bits=bits))  # fmt: skip
    train_codes = pattern_codes(torch.from_numpy(nearest_patterns(train_set.targets, centroids)), bits)
    val_patterns = nearest_patterns(val_set.targets, centroids)
    val_codes = pattern_codes(torch.from_numpy(val_patterns), bits)
    optimiser = torch.optim.SGD(model.parameters(), lr=resolved(config, "learning_rate"))
    rng = np.random.default_rng(config.seed)

    def evaluate(pairs: PairSet, codes: torch.Tensor) -> tuple[float, np.ndarray]:
        model.eval()
        with torch.no_grad():
            outputs = torch.cat([model(torch.from_numpy(pairs.windows(rows))) for rows in
                                 batches(len(codes), 4096, None)])  # fmt: skip
        return float(torch.mean((outputs - codes) ** 2)), outputs.numpy()

    history = []
    tracker = BestEpoch(model, patience_epochs=resolved(config, "patience_epochs"), time_budget_s=config.time_budget_s)
    progress = progress_bar(range(1, resolved(config, "max_epochs") + 1), desc="paper epochs", unit="epoch")
    for epoch in progress:
        model.train()
        total, count = 0.0, 0
        for rows in batches(len(train_codes), resolved(config, "batch_size"), rng):
            outputs = model(torch.from_numpy(train_set.windows(rows)))
            loss = 0.5 * torch.sum((outputs - train_codes[rows]) ** 2)  # E = ½Σ(t − o)², summed: per-sample steps
            optimiser.zero_grad()
            loss.backward()
            optimiser.step()
            total += float(torch.sum((outputs.detach() - train_codes[rows]) ** 2))
            count += rows.size * bits
        train_mse = total / count
        val_mse, _ = evaluate(val_set, val_codes)
        history.append({"epoch": epoch, "train_loss": train_mse, "val_loss": val_mse})
        progress.set_postfix(train=f"{train_mse:.4f}", val=f"{val_mse:.4f}")
        stop_now = tracker.update(val_mse)
        if train_mse <= config.error_goal:
            tracker.stopped_by = "error goal reached"
            break
        if stop_now:
            break
    tracker.restore_best()
    _, val_outputs = evaluate(val_set, val_codes)
    indices, decoded = decode_patterns(val_outputs, centroids)
    smoothing = Smoothing(resolved(config, "smoothing_frames"))
    smoothed = _smooth_per_clip(decoded, val_set.clip_of_row, smoothing)
    mean_face = np.mean(train_set.targets, axis=0, keepdims=True)
    metrics = {
        "val_bit_mse": tracker.best,
        "val_pattern_accuracy": float(np.mean(indices == val_patterns)),
        "val_rmse_fap": _per_clip_rmse(val_set.targets, smoothed, val_set.clip_of_row),
        "val_rmse_fap_unsmoothed": _per_clip_rmse(val_set.targets, decoded, val_set.clip_of_row),
        "val_rmse_fap_nearest_pattern_oracle": _per_clip_rmse(val_set.targets, centroids[val_patterns], None),
        "val_rmse_fap_mean_face": _per_clip_rmse(
            val_set.targets, np.broadcast_to(mean_face, val_set.targets.shape), None
        ),  # fmt: skip
        "stopped_by": tracker.stopped_by,
        "epochs": len(history),
    }
    return model, history, metrics


def _smooth_per_clip(values: np.ndarray, clip_of_row: np.ndarray, smoothing: Smoothing) -> np.ndarray:
    """Smoothing runs along each clip's own frames (valid rows of one clip are consecutive output frames)."""
    out = np.empty_like(values)
    for clip in np.unique(clip_of_row):
        rows = clip_of_row == clip
        out[rows] = smooth_frames(values[rows], smoothing)
    return out


def pad_sequences(sequences: list[np.ndarray]) -> torch.Tensor:
    """Per clip (L_i, D) → (B, D, max L): shorter clips repeat their last frame (what clamping would give)."""
    length = max(len(x) for x in sequences)
    padded = [np.concatenate([x, np.repeat(x[-1:], length - len(x), 0)]) if len(x) < length else x for x in sequences]
    return torch.from_numpy(np.stack(padded)).transpose(1, 2)


def train_default(config: TrainConfig, train_set: SequenceSet, val_set: SequenceSet, *, past_frames: int,
                  future_frames: int):  # fmt: skip
    """AdamW regression of standardised FAPs over whole clips; returns (model, history, validation metrics)."""
    all_targets = np.concatenate(train_set.targets)  # (N, K)
    mean, std = output_statistics(all_targets)  # (K,), (K,)
    net_config = DefaultNetConfig(past_frames=past_frames, future_frames=future_frames,
                                  feature_dimension=train_set.sequences[0].shape[1],
                                  output_dimension=all_targets.shape[1])  # fmt: skip
    model = DefaultNet(net_config)
    model.set_output_statistics(torch.from_numpy(mean).float(), torch.from_numpy(std).float())
    epochs = resolved(config, "max_epochs")
    clips_per_batch = 16
    optimiser = torch.optim.AdamW(model.parameters(), lr=resolved(config, "learning_rate"), weight_decay=1e-2)
    steps_per_epoch = math.ceil(len(train_set.sequences) / clips_per_batch)
    scheduler = torch.optim.lr_scheduler.OneCycleLR(optimiser, max_lr=resolved(config, "learning_rate"),
                                                    total_steps=epochs * steps_per_epoch)  # fmt: skip
    rng = np.random.default_rng(config.seed)

    def step_outputs(data: SequenceSet, clips: np.ndarray) -> tuple[torch.Tensor, torch.Tensor]:
        """Standardised predictions and targets (n, K) of the valid output frames of `clips`."""
        stride = model.config.input_stride
        hidden = model.trunk(pad_sequences([data.sequences[i] for i in clips]))  # (B, C, P)
        gathered = torch.cat([hidden[b, :, torch.from_numpy(data.starts[i] // stride)].T for b, i in enumerate(clips)])
        predicted = model.head(gathered)  # (n, K)
        targets = torch.from_numpy((np.concatenate([data.targets[i] for i in clips]) - mean) / std).float()
        return predicted, targets

    def predict(data: SequenceSet) -> tuple[np.ndarray, np.ndarray]:
        model.eval()
        with torch.no_grad():
            parts = [step_outputs(data, clips) for clips in batches(len(data.sequences), 64, None)]
        return torch.cat([p for p, _ in parts]).numpy(), torch.cat([t for _, t in parts]).numpy()

    history = []
    tracker = BestEpoch(model, patience_epochs=resolved(config, "patience_epochs"), time_budget_s=config.time_budget_s)
    progress = progress_bar(range(1, epochs + 1), desc="default epochs", unit="epoch")
    for epoch in progress:
        model.train()
        total, count = 0.0, 0
        for clips in batches(len(train_set.sequences), clips_per_batch, rng):
            predicted, targets = step_outputs(train_set, clips)
            loss = torch.nn.functional.mse_loss(predicted, targets)
            optimiser.zero_grad()
            loss.backward()
            optimiser.step()
            scheduler.step()
            total += float(loss.detach()) * len(targets)
            count += len(targets)
        predicted, targets = predict(val_set)
        val_loss = float(np.mean((predicted - targets) ** 2))
        history.append({"epoch": epoch, "train_loss": total / count, "val_loss": val_loss})
        progress.set_postfix(train=f"{total / count:.4f}", val=f"{val_loss:.4f}")
        if tracker.update(val_loss):
            break
    tracker.restore_best()
    predicted, targets = predict(val_set)
    predicted_fap, truth_fap = predicted * std + mean, targets * std + mean  # (N, K) FAP units
    metrics = {
        "val_standardised_mse": tracker.best,
        **_rmse_summary(truth_fap, predicted_fap, np.broadcast_to(mean, truth_fap.shape), config.extra["output_faps"]),
        "stopped_by": tracker.stopped_by,
        "epochs": len(history),
    }
    return model, history, metrics


ROTATION_FAPS = frozenset({23, 24, 25, 26, 48, 49, 50})  # 1e-5 rad, not FAPU: reported apart


def _rmse_summary(truth: np.ndarray, predicted: np.ndarray, mean_face: np.ndarray, faps: list[int]) -> dict:
    """Validation RMSE in FAP units: mean over translation FAPs, mean over the head rotations, and per FAP."""
    rmse = np.sqrt(np.mean((truth - predicted) ** 2, axis=0))  # (K,)
    baseline = np.sqrt(np.mean((truth - mean_face) ** 2, axis=0))  # (K,)
    translation = np.array([f not in ROTATION_FAPS for f in faps])
    summary = {
        "val_rmse_fap": float(rmse[translation].mean()),
        "val_rmse_fap_mean_face": float(baseline[translation].mean()),
        "val_rmse_fap_by_fap": {str(f): round(float(v), 2) for f, v in zip(faps, rmse, strict=True)},
        "val_rmse_fap_mean_face_by_fap": {str(f): round(float(v), 2) for f, v in zip(faps, baseline, strict=True)},
    }
    if (~translation).any():
        summary["val_rmse_head_rotation_1e5rad"] = float(rmse[~translation].mean())
        summary["val_rmse_head_rotation_1e5rad_mean_face"] = float(baseline[~translation].mean())
    return summary


def train(config: TrainConfig, prepared_dir: Path, out_dir: Path, *, patterns_path: Path | None = None,
          cache_dir: Path | None = None) -> dict:  # fmt: skip
    """Run one training; writes checkpoint.pt, run.json and loss.png into `out_dir` and returns run.json's dict."""
    from speechface_training import features as features_package
    from speechface_training.video import read_manifest

    if config.preset not in PRESET_DEFAULTS:
        raise DatasetError(f"unknown preset {config.preset!r}: choose 'paper' or 'default'")
    torch.set_num_threads(config.threads)
    seed_everything(config.seed)
    started = time.monotonic()
    prepared_dir, out_dir = Path(prepared_dir), Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    manifest = read_manifest(prepared_dir)
    train_entries, val_entries = split_clips(manifest, config.max_clips)

    from speechface_training.features.config import feature_lookahead_seconds, feature_names, preset_config

    feature_config = preset_config(config.preset)
    features_json = feature_config.to_dict()
    feature_lookahead_s = feature_lookahead_seconds(feature_config)
    if config.preset == "paper":
        future = PRESET_DEFAULTS["paper"]["future_frames"]
    else:
        future = future_frames_for_budget(features_json, feature_lookahead_s, LOOKAHEAD_BUDGET_S)
    # paper: 3 past frames (6 in all); default: the rest of the convolutions' receptive field
    past = resolved(config, "past_frames") or DefaultNetConfig().receptive_field - 1 - future
    timing = window_timing(features_json, past_frames=past, future_frames=future,
                           output_frame_rate_hz=resolved(config, "output_frame_rate_hz"))  # fmt: skip

    def extract(samples: np.ndarray) -> np.ndarray:  # (M,) at the feature rate → (F, D)
        return features_package.extract_features_at_rate(samples, feature_config)

    cache = FeatureCache(cache_dir or prepared_dir.parent / "cache", features_json)
    centroids = None
    if config.preset == "paper":
        output_faps, centroids = load_pattern_book(patterns_path or Path("training/reports/patterns-grid-s1.json"))
        augmentations = [Augmentation()]
    else:
        available = set(int(f) for f in manifest["fap_ids"])
        output_faps = [f for f in DEFAULT_OUTPUT_FAPS if f in available]
        augmentations = [Augmentation(), *draw_augmentations(config.augmented_copies, seed=config.seed + 1)]
    config.extra["output_faps"] = output_faps

    train_pairs = build_pairs(train_entries, prepared_dir, fap_ids=output_faps, timing=timing,
                              augmentations=augmentations, extract=extract, cache=cache,
                              description="train features")  # fmt: skip
    val_pairs = build_pairs(val_entries, prepared_dir, fap_ids=output_faps, timing=timing,
                            augmentations=[Augmentation()], extract=extract, cache=cache,
                            description="val features")  # fmt: skip
    feature_seconds = time.monotonic() - started

    clean_features = [p.features for p in train_pairs if p.augmentation == "clean"]
    mean, std = features_package.feature_statistics(clean_features)  # (D,), (D,)
    std = np.maximum(std, feature_config.normalization.stdFloor)
    normalization = {"kind": feature_config.normalization.kind, "mean": mean.tolist(), "std": std.tolist()}

    def normalise(frames: np.ndarray) -> np.ndarray:  # exactly the runtime's normalisation
        if feature_config.normalization.kind == "global":
            return features_package.global_normalize(frames, feature_config, mean=mean, std=std)
        return features_package.causal_normalize(frames, feature_config, prior_mean=mean, prior_std=std)[0]

    training_started = time.monotonic()
    if config.preset == "paper":
        train_set, val_set = concatenate_pairs(train_pairs, normalise), concatenate_pairs(val_pairs, normalise)
        model, history, metrics = train_paper(config, train_set, val_set, centroids, out_dir)
        pair_counts = (len(train_set.targets), len(val_set.targets))
    else:
        windows = dict(past_frames=timing.past_frames, future_frames=timing.future_frames)
        train_seq, val_seq = (
            sequence_set(train_pairs, normalise, **windows),
            sequence_set(val_pairs, normalise, **windows),
        )
        model, history, metrics = train_default(config, train_seq, val_seq, **windows)
        pair_counts = (sum(len(t) for t in train_seq.targets), sum(len(t) for t in val_seq.targets))
    training_seconds = time.monotonic() - training_started

    with atomic_writer(out_dir / "checkpoint.pt") as handle:  # a killed run never leaves half a checkpoint
        torch.save(model.state_dict(), handle)
    save_loss_plot(history, out_dir / "loss.png", f"{config.preset}: squared error per output")
    run = {
        "preset": config.preset,
        "data_name": config.extra.get("data_name") or prepared_dir.name,
        "config": asdict(config),
        "model_config": asdict(model.config),
        "features": features_json,
        "feature_lookahead_s": feature_lookahead_s,
        "feature_names": feature_names(feature_config),
        "normalization": normalization,
        "timing": asdict(timing),
        "output_faps": output_faps,
        "patterns": None if centroids is None else {"faps": output_faps, "centroids": centroids.tolist()},
        "smoothing_frames": resolved(config, "smoothing_frames"),
        "data": {
            "prepared": str(prepared_dir),
            "train_clips": len(train_entries),
            "val_clips": len(val_entries),
            "train_pairs": int(pair_counts[0]),
            "val_pairs": int(pair_counts[1]),
            "augmented_copies": len(augmentations) - 1,
        },
        "history": history,
        "metrics": metrics,
        "seconds": run_seconds(started, feature_seconds=feature_seconds, training_seconds=training_seconds),
    }
    write_json_atomic(out_dir / "run.json", run, indent=2)  # written last: a run.json means a finished run
    return run
