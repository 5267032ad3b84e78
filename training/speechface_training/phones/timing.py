"""Phone segments, their TSV file, and the phone classes of the closure metrics.

Phones are ARPAbet in upper case without stress digits (CMUdict's and pocketsphinx's set), with `SIL` for
silence. Festival's `radio` phone set is mapped onto it (`pau` → SIL, `ax` → AH, ...): both sides of a
comparison then speak one vocabulary.

TSV columns: start_s, end_s (seconds from the first sample), phone, word (the word it belongs to; empty for
silence or when unknown). A header row names them.
"""

from __future__ import annotations

import csv
import io
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

from speechface_training.atomic import write_text_atomic

SILENCE = "SIL"

# Low vowels and diphthongs that start low: the most open mouth of English. AH is left out on purpose: pocketsphinx
# labels schwa AH, and a schwa is barely open.
OPEN_VOWELS: frozenset[str] = frozenset({"AA", "AE", "AO", "AW", "AY"})
BILABIALS: frozenset[str] = frozenset({"P", "B", "M"})
LABIODENTALS: frozenset[str] = frozenset({"F", "V"})
ROUNDED: frozenset[str] = frozenset({"UW", "W"})
SPREAD_VOWELS: frozenset[str] = frozenset({"IY", "IH", "EH", "EY"})

# Festival `radio` phone set → ARPAbet; the rest are the same letters in upper case.
_FESTIVAL_TO_ARPABET = {
    "pau": SILENCE,
    "h#": SILENCE,
    "brth": SILENCE,
    "ax": "AH",
    "axr": "ER",
    "ix": "IH",
    "el": "L",
    "em": "M",
    "en": "N",
    "nx": "N",
    "dx": "T",
}
_SPHINX_SILENCES = frozenset({"SIL", "+SPN+", "+NSN+", "+BREATH+", "+COUGH+", "+NOISE+", "+UM+", "+UH+"})

TSV_HEADER = ("start_s", "end_s", "phone", "word")


class PhoneTimingError(ValueError):
    """A phone timing file or list that cannot be used; the message names the problem and the fix."""


@dataclass(frozen=True)
class PhoneSegment:
    start_s: float  # seconds from the first sample
    end_s: float  # seconds, > start_s
    phone: str  # ARPAbet, upper case, no stress digit; SIL for silence
    word: str = ""  # the word it belongs to, lower case; "" for silence or unknown

    @property
    def midpoint_s(self) -> float:
        return 0.5 * (self.start_s + self.end_s)


def normalize_phone(name: str) -> str:
    """A Festival, CMUdict or pocketsphinx phone name → the ARPAbet name used here (SIL for any silence/noise)."""
    lowered = name.strip().lower()
    if lowered in _FESTIVAL_TO_ARPABET:
        return _FESTIVAL_TO_ARPABET[lowered]
    upper = name.strip().upper().rstrip("012")
    if upper in _SPHINX_SILENCES or upper.startswith("+"):
        return SILENCE
    return upper


def check_segments(segments: Sequence[PhoneSegment], *, source: str) -> None:
    """Raise PhoneTimingError unless the segments are finite, each positive in length and in time order."""
    previous_end = -1e-9
    for index, segment in enumerate(segments):
        if not (segment.end_s > segment.start_s >= previous_end - 1e-6):
            raise PhoneTimingError(
                f"{source}: segment {index} ({segment.phone} {segment.start_s:.3f}-{segment.end_s:.3f} s) is empty "
                "or overlaps the one before; regenerate the file"
            )
        previous_end = segment.end_s


def merge_silences(segments: Iterable[PhoneSegment]) -> list[PhoneSegment]:
    """Adjacent SIL segments joined into one (aligners emit several; a pause is one pause)."""
    merged: list[PhoneSegment] = []
    for segment in segments:
        if merged and segment.phone == SILENCE and merged[-1].phone == SILENCE:
            merged[-1] = PhoneSegment(merged[-1].start_s, segment.end_s, SILENCE)
        else:
            merged.append(segment)
    return merged


def format_phone_tsv(segments: Sequence[PhoneSegment]) -> str:
    buffer = io.StringIO()
    writer = csv.writer(buffer, delimiter="\t", lineterminator="\n")
    writer.writerow(TSV_HEADER)
    for segment in segments:
        writer.writerow([f"{segment.start_s:.5f}", f"{segment.end_s:.5f}", segment.phone, segment.word])
    return buffer.getvalue()


def write_phone_tsv(path: Path | str, segments: Sequence[PhoneSegment]) -> None:
    """Write the segments atomically (a resumed run sees the whole file or none)."""
    check_segments(segments, source=str(path))
    write_text_atomic(path, format_phone_tsv(segments))


def read_phone_tsv(path: Path | str) -> list[PhoneSegment]:
    path = Path(path)
    if not path.is_file():
        raise PhoneTimingError(f"no phone timing file at {path}: run `synthesize` or `align` first")
    rows = list(csv.reader(path.read_text(encoding="utf-8").splitlines(), delimiter="\t"))
    if not rows or tuple(rows[0][:3]) != TSV_HEADER[:3]:
        raise PhoneTimingError(f"{path}: the header must be {' '.join(TSV_HEADER)}; regenerate the file")
    segments = []
    for line, row in enumerate(rows[1:], start=2):
        try:
            segments.append(PhoneSegment(float(row[0]), float(row[1]), row[2], row[3] if len(row) > 3 else ""))
        except (ValueError, IndexError) as error:
            raise PhoneTimingError(f"{path}:{line}: {error}; regenerate the file") from error
    check_segments(segments, source=str(path))
    return segments
