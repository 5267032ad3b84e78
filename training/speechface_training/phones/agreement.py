"""How well an alignment agrees with exact phone timings (Festival's), before its labels are trusted.

- Boundary error: for each boundary between two exact phones, the distance to the nearest boundary of the
  alignment, in ms; reported as its median and 90th percentile.
- Midpoint label match: the share of exact non-silence phones whose midpoint falls in an aligned phone of the same
  name. Festival's lexicon and CMUdict disagree on some words, so 100 % is not reachable even for a perfect aligner.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from speechface_training.phones.timing import SILENCE, PhoneSegment, PhoneTimingError, merge_silences


@dataclass(frozen=True)
class AlignmentAgreement:
    boundaries: int  # exact boundaries compared
    median_boundary_error_ms: float
    p90_boundary_error_ms: float
    phones: int  # exact non-silence phones compared
    midpoint_label_match: float  # fraction in [0, 1]

    def to_json(self) -> dict[str, float | int]:
        return dict(self.__dict__)


def _boundaries(segments: Sequence[PhoneSegment]) -> np.ndarray:
    return np.array([segment.end_s for segment in segments[:-1]], dtype=np.float64)  # (S - 1,) seconds


def label_at(segments: Sequence[PhoneSegment], time_s: float) -> str | None:
    for segment in segments:
        if segment.start_s <= time_s < segment.end_s:
            return segment.phone
    return None


def alignment_agreement(
    exact: Sequence[Sequence[PhoneSegment]], aligned: Sequence[Sequence[PhoneSegment]]
) -> AlignmentAgreement:
    """Agreement pooled over utterances: exact[i] and aligned[i] are the phones of utterance i."""
    if len(exact) != len(aligned) or not exact:
        raise PhoneTimingError(f"need one alignment per exact utterance, got {len(exact)} and {len(aligned)}")
    errors_s: list[np.ndarray] = []
    matches, compared = 0, 0
    for truth, estimate in zip(exact, aligned, strict=True):
        truth, estimate = merge_silences(truth), merge_silences(estimate)
        truth_boundaries, estimate_boundaries = _boundaries(truth), _boundaries(estimate)
        if truth_boundaries.size and estimate_boundaries.size:
            distances = np.abs(truth_boundaries[:, None] - estimate_boundaries[None, :])  # (B_true, B_est)
            errors_s.append(distances.min(axis=1))
        for segment in truth:
            if segment.phone == SILENCE:
                continue
            compared += 1
            matches += int(label_at(estimate, segment.midpoint_s) == segment.phone)
    if not errors_s or compared == 0:
        raise PhoneTimingError("no phone boundaries to compare: the utterances have one phone or none")
    errors_ms = np.concatenate(errors_s) * 1000.0
    return AlignmentAgreement(
        boundaries=int(errors_ms.size),
        median_boundary_error_ms=float(np.median(errors_ms)),
        p90_boundary_error_ms=float(np.percentile(errors_ms, 90)),
        phones=compared,
        midpoint_label_match=matches / compared,
    )


@dataclass(frozen=True)
class KeptAgreement:
    kept_phones: int  # non-silence phones kept
    precision: float  # share of kept phones whose midpoint lies in an exact phone of the same name
    coverage: float  # share of exact non-silence phones whose midpoint lies in a kept phone


def kept_agreement(exact: Sequence[Sequence[PhoneSegment]], kept: Sequence[Sequence[PhoneSegment]]) -> KeptAgreement:
    """How right and how complete a partial labelling (confident words only, gaps = unknown) is, pooled."""
    if len(exact) != len(kept) or not exact:
        raise PhoneTimingError(f"need one labelling per exact utterance, got {len(exact)} and {len(kept)}")
    right, kept_count, covered, total = 0, 0, 0, 0
    for truth, estimate in zip(exact, kept, strict=True):
        for segment in estimate:
            if segment.phone != SILENCE:
                kept_count += 1
                right += int(label_at(truth, segment.midpoint_s) == segment.phone)
        for segment in truth:
            if segment.phone != SILENCE:
                total += 1
                covered += int(label_at(estimate, segment.midpoint_s) not in (None, SILENCE))
    if total == 0:
        raise PhoneTimingError("the exact utterances have no phones")
    return KeptAgreement(kept_count, right / kept_count if kept_count else 0.0, covered / total)
