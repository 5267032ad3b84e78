"""ISODATA clustering with split and merge (Ball & Hall 1965; the steps of Tou & Gonzalez 1974, ch. 3.3).

The paper clusters FAP frames with "an improved ISODATA" and tunes: expected number of classes (64), maximum
iterations (200), minimum samples per class, a split parameter P in [0.5, 1] and a merge parameter C in [1, 1.5].
This module is the algorithm alone: numpy arrays in, centres and labels out; `cluster.py` applies it to FAP data.

Our reading of the parameters, which the paper does not define (written down because it changes the result):
- Distances are Euclidean in the caller's units (FAP units for `cluster`, the units equation (1) measures in).
  For the thresholds the data is divided by one global scale, s = the data's largest per-dimension standard
  deviation; centres are returned in the caller's units. Two other scales were tried and rejected: standardising
  each dimension separately (a dimension carrying only tracker noise then has a class spread equal to the data's,
  and every class splits on noise), and the RMS per-dimension standard deviation (on GRID s1 FAPs the lip and lid
  dimensions are 2-3 times that, so classes kept splitting to 74-189 classes; the paper found 18-33).
- Split threshold theta_S = P * s: a class is loose when its largest per-dimension standard deviation exceeds P
  times the data's largest spread. P in [0.5, 1] thus means "spread more than half to all of the data's spread".
- Merge threshold theta_C = C * (mean distance of samples to their class centre, over all samples), recomputed each
  iteration: two centres closer than C class radii do not describe distinct classes.
- A split moves the two new centres by +/- `split_step` times the largest standard deviation along that one
  dimension (Tou & Gonzalez's gamma_j = k * sigma_j,max, 0 < k <= 1).
- The initial centres are `initial_classes` samples drawn without replacement with the fixed seed (the paper notes
  that the initial centres change the result). Ties in assignment go to the lower class index. Given the same
  data and config the result is identical run to run.

Tou & Gonzalez's steps, as implemented in `isodata`:
 1. Start with `initial_classes` centres.
 2. Assign every sample to its nearest centre (Euclidean).
 3. Discard classes with fewer than `min_samples_per_class` samples (their samples are reassigned in step 2 of
    the next pass; here immediately, so that every returned sample has a class).
 4. Recompute each centre as the mean of its samples.
 5-6. Mean distance D_j of class j's samples to its centre; overall mean distance D over all samples.
 7. On the last iteration go to the merge step with theta_C = 0 (no merge) and stop. If there are at most K/2
    classes, split (8). On even iterations, or with at least 2K classes, merge (11). Otherwise split.
 8-10. Split every class whose largest per-dimension standard deviation exceeds theta_S and that either is large
    and loose (D_j > D and N_j > 2 (min_samples_per_class + 1)) or belongs to too few classes (at most K/2).
    If any class split, go back to 2.
 11-13. Merge up to `max_merges_per_iteration` pairs of centres closer than theta_C, closest first, each class
    merged at most once per iteration, into the sample-count-weighted mean.
 14. Stop after `max_iterations`, or earlier once an iteration changes neither the classes nor any label.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


class IsodataError(ValueError):
    """Invalid ISODATA input or parameters; the message names the problem and the fix."""


@dataclass(frozen=True)
class IsodataConfig:
    expected_classes: int = 64  # K: the paper's "number of expected classes"
    max_iterations: int = 200  # I: the paper's "maximum training times"
    min_samples_per_class: int = 5  # theta_N: classes with fewer samples are discarded
    split_parameter: float = 0.75  # P in [0.5, 1]: theta_S in data standard deviations (see module doc)
    merge_parameter: float = 1.25  # C in [1, 1.5]: theta_C in mean sample-to-centre distances
    max_merges_per_iteration: int = 2  # L: at most this many pairs merge in one iteration
    split_step: float = 0.5  # k: new centres at +/- k * sigma_max along the loosest dimension
    initial_classes: int | None = None  # initial centres; None = K // 2
    seed: int = 0  # picks the initial centres

    def validate(self) -> None:
        if self.expected_classes < 1:
            raise IsodataError(f"expected_classes must be >= 1, got {self.expected_classes}")
        if self.max_iterations < 1:
            raise IsodataError(f"max_iterations must be >= 1, got {self.max_iterations}")
        if self.min_samples_per_class < 1:
            raise IsodataError(f"min_samples_per_class must be >= 1, got {self.min_samples_per_class}")
        if not self.split_parameter > 0:
            raise IsodataError(f"split_parameter P must be > 0 (the paper uses [0.5, 1]), got {self.split_parameter}")
        if not self.merge_parameter >= 0:
            raise IsodataError(f"merge_parameter C must be >= 0 (the paper uses [1, 1.5]), got {self.merge_parameter}")
        if self.max_merges_per_iteration < 0:
            raise IsodataError(f"max_merges_per_iteration must be >= 0, got {self.max_merges_per_iteration}")
        if not 0 < self.split_step <= 1:
            raise IsodataError(f"split_step k must be in (0, 1], got {self.split_step}")
        if self.initial_classes is not None and self.initial_classes < 1:
            raise IsodataError(f"initial_classes must be >= 1 or None, got {self.initial_classes}")


@dataclass(frozen=True)
class IsodataResult:
    centres: np.ndarray  # (classes, dims) in the input's units
    labels: np.ndarray  # (samples,) int64 class index of each input sample
    counts: np.ndarray  # (classes,) int64 samples per class
    iterations: int  # iterations run (<= max_iterations)
    converged: bool  # True when it stopped because nothing changed
    history: list[dict[str, int]] = field(default_factory=list)  # per iteration: classes, splits, merges, discards


def _nearest(samples: np.ndarray, centres: np.ndarray) -> np.ndarray:
    """Index of the nearest centre for each sample; (N, D), (K, D) -> (N,). Ties go to the lower index."""
    # |x - c|^2 = |x|^2 - 2 x.c + |c|^2; |x|^2 is the same for every centre, so it is left out.
    scores = (centres * centres).sum(axis=1)[None, :] - 2.0 * samples @ centres.T  # (N, K)
    return np.argmin(scores, axis=1)


def _class_statistics(
    samples: np.ndarray, labels: np.ndarray, classes: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Counts (K,), means (K, D) and per-dimension standard deviations (K, D) of each class."""
    counts = np.bincount(labels, minlength=classes).astype(np.int64)  # (K,)
    dims = samples.shape[1]
    # One bincount over (label, dimension) cells: flat index label * D + d.
    cells = (labels[:, None] * dims + np.arange(dims)[None, :]).ravel()  # (N * D,)
    sums = np.bincount(cells, weights=samples.ravel(), minlength=classes * dims).reshape(classes, dims)
    squares = np.bincount(cells, weights=(samples * samples).ravel(), minlength=classes * dims).reshape(classes, dims)
    safe = np.maximum(counts, 1)[:, None].astype(np.float64)
    means = sums / safe  # (K, D)
    variances = np.maximum(squares / safe - means * means, 0.0)
    return counts, means, np.sqrt(variances)


def _assign_discard_update(
    x: np.ndarray, centres: np.ndarray, min_samples: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, int]:
    """Steps 2-4: labels (N,), counts (K,), new centres (K, D), sigmas (K, D) and the number of classes discarded.

    Samples of a discarded class are reassigned to the remaining centres at once, so that every sample keeps a
    class; if every class is under the minimum the largest is kept, so that the data keeps one class.
    """
    labels = _nearest(x, centres)
    discarded = 0
    while True:
        counts = np.bincount(labels, minlength=len(centres))
        keep = counts >= min_samples
        if keep.all():
            break
        if not keep.any():
            keep[np.argmax(counts)] = True
        discarded += int((~keep).sum())
        centres = centres[keep]
        labels = _nearest(x, centres)
    counts, centres, sigmas = _class_statistics(x, labels, len(centres))
    return labels, counts, centres, sigmas, discarded


def isodata(
    samples: np.ndarray, config: IsodataConfig | None = None, *, initial_centres: np.ndarray | None = None
) -> IsodataResult:
    """Cluster `samples` (N, D) with ISODATA; see the module docstring for the steps and our parameter reading.

    `initial_centres` (K0, D), in the samples' units, replaces the seeded draw of `config.initial_classes` samples.
    """
    config = config or IsodataConfig()
    config.validate()
    data = np.asarray(samples, dtype=np.float64)
    if data.ndim != 2 or data.shape[0] == 0 or data.shape[1] == 0:
        raise IsodataError(f"samples must be a non-empty (samples, dims) array, got shape {data.shape}")
    if not np.all(np.isfinite(data)):
        raise IsodataError("samples contain NaN or infinite values: drop invalid frames before clustering")
    sample_count = data.shape[0]
    if sample_count < config.min_samples_per_class:
        raise IsodataError(
            f"{sample_count} samples cannot fill one class of min_samples_per_class="
            f"{config.min_samples_per_class}: give more samples or lower the minimum"
        )

    offset = data.mean(axis=0)  # (D,)
    scale = float(np.max(data.std(axis=0)))  # s, in the caller's units
    scale = scale if scale > 0 else 1.0
    x = (data - offset) / scale  # (N, D), in units of s

    rng = np.random.default_rng(config.seed)
    k_expected = config.expected_classes
    initial = config.initial_classes if config.initial_classes is not None else max(1, k_expected // 2)
    initial = min(initial, sample_count)
    if initial_centres is None:
        centres = x[np.sort(rng.choice(sample_count, size=initial, replace=False))].copy()  # (K, D)
    else:
        given = np.asarray(initial_centres, dtype=np.float64)
        if given.ndim != 2 or given.shape[1] != data.shape[1] or len(given) == 0:
            raise IsodataError(f"initial_centres must be (classes, {data.shape[1]}), got shape {given.shape}")
        centres = (given - offset) / scale

    history: list[dict[str, int]] = []
    labels = np.full(sample_count, -1, dtype=np.int64)
    converged = False
    iteration = 0
    for iteration in range(1, config.max_iterations + 1):
        # Steps 2-4: assign, discard tiny classes, recompute centres.
        new_labels, counts, centres, sigmas, discarded = _assign_discard_update(
            x, centres, config.min_samples_per_class
        )
        labels_changed = not np.array_equal(new_labels, labels)
        labels = new_labels

        # Steps 5-6: mean distance of each class's samples to its centre, and over all samples.
        distances = np.linalg.norm(x - centres[labels], axis=1)  # (N,)
        class_mean_distance = np.bincount(labels, weights=distances, minlength=len(centres)) / counts  # (K,)
        overall_mean_distance = float(distances.mean())

        last = iteration == config.max_iterations
        record = {"iteration": iteration, "classes": len(centres), "splits": 0, "merges": 0, "discards": discarded}
        classes = len(centres)
        do_split = not last and (classes <= k_expected // 2 or not (iteration % 2 == 0 or classes >= 2 * k_expected))
        if do_split:
            # Steps 8-10.
            loosest = np.argmax(sigmas, axis=1)  # (K,)
            sigma_max = sigmas[np.arange(classes), loosest]  # (K,)
            large_and_loose = (class_mean_distance > overall_mean_distance) & (
                counts > 2 * (config.min_samples_per_class + 1)
            )
            to_split = (sigma_max > config.split_parameter) & (large_and_loose | (classes <= k_expected // 2))
            # Never split a class into halves that could not each hold the minimum.
            to_split &= counts >= 2 * config.min_samples_per_class
            if to_split.any():
                split_indices = np.flatnonzero(to_split)
                step = np.zeros((len(split_indices), x.shape[1]))
                step[np.arange(len(split_indices)), loosest[split_indices]] = (
                    config.split_step * sigma_max[split_indices]
                )
                plus = centres[split_indices] + step
                centres = centres.copy()
                centres[split_indices] = centres[split_indices] - step
                centres = np.concatenate([centres, plus], axis=0)
                record["splits"] = len(split_indices)
                record["classes"] = len(centres)
                history.append(record)
                continue

        # Steps 11-13 (no merging on the last iteration: theta_C = 0).
        merge_threshold = 0.0 if last else config.merge_parameter * overall_mean_distance
        merges = 0
        if classes > 1 and config.max_merges_per_iteration > 0 and merge_threshold > 0:
            pair_distances = np.linalg.norm(centres[:, None, :] - centres[None, :, :], axis=2)  # (K, K)
            rows, cols = np.triu_indices(classes, k=1)
            pair_d = pair_distances[rows, cols]
            close = np.flatnonzero(pair_d < merge_threshold)
            order = close[np.argsort(pair_d[close], kind="stable")]
            merged = np.zeros(classes, dtype=bool)
            new_centres: list[np.ndarray] = []
            for pair in order:
                if merges >= config.max_merges_per_iteration:
                    break
                i, j = int(rows[pair]), int(cols[pair])
                if merged[i] or merged[j]:
                    continue
                merged[i] = merged[j] = True
                new_centres.append((counts[i] * centres[i] + counts[j] * centres[j]) / (counts[i] + counts[j]))
                merges += 1
            if merges:
                centres = np.concatenate([centres[~merged], np.stack(new_centres)], axis=0)
        record["merges"] = merges
        record["classes"] = len(centres)
        history.append(record)
        if last:
            break
        if merges == 0 and discarded == 0 and not labels_changed:
            converged = True
            break

    # Polish: repeat steps 2-4 until the labels settle, so that the returned labels are each sample's nearest
    # returned centre, every centre is the mean of its samples and every class holds the minimum.
    for _ in range(50):
        new_labels, counts, centres, _, _ = _assign_discard_update(x, centres, config.min_samples_per_class)
        if np.array_equal(new_labels, labels):
            break
        labels = new_labels
    labels = new_labels
    return IsodataResult(
        centres=centres * scale + offset,
        labels=labels,
        counts=counts,
        iterations=iteration,
        converged=converged,
        history=history,
    )
