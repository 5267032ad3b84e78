"""The fixed split by speaker and by voice: which voices and speakers training and tuning may use.

- GRID s1: its clips keep the split of `split.tsv` beside the data (one speaker; the face side learns from it).
- LibriSpeech sample: each speaker by a hash of the speaker id: SHA-256 of "librispeech:ID", first 8 hex digits
  mod 100: < 80 train, < 90 val, else test. Stable across machines and runs, independent of the file order.
- Synthetic voices: named below, train or held-out (espeak-ng's female variants f1, f2, f4 of its train voices
  en-us and en-gb train; f3, the variant of the held-out en-us+f3, is on no base a train voice). A speaker behind
  two engines (Festival's and flite's `kal`, `slt`) sits on one side. MBROLA voices are held-out only: never
  train or tune on them.

`write_voice_split` writes the whole table (reference/voice-split.tsv, checked by a test to equal what this module
says); `split_of` answers for one voice.
"""

from __future__ import annotations

import csv
import hashlib
import io
import re
from dataclasses import dataclass
from pathlib import Path

SPLITS = ("train", "val", "test", "held-out")


@dataclass(frozen=True)
class VoiceEntry:
    corpus: str  # festival, flite, espeak-ng, mbrola, librispeech, grid-s1
    voice: str  # voice name, speaker id, or 'all clips'
    split: str  # one of SPLITS; GRID s1: 'split.tsv'
    timings: str  # exact (synthesiser), pocketsphinx-aligned, pocketsphinx-recognised
    note: str = ""


SYNTHETIC_VOICES: tuple[VoiceEntry, ...] = (
    VoiceEntry("festival", "kal_diphone", "train", "exact", "US male diphone (same speaker as flite kal, kal16)"),
    VoiceEntry("festival", "ked_diphone", "held-out", "exact", "US male diphone"),
    VoiceEntry("festival", "cmu_us_slt_arctic_hts", "held-out", "exact", "US female HMM (same speaker as flite slt)"),
    VoiceEntry("flite", "kal", "train", "pocketsphinx-aligned", "same speaker as festival kal_diphone"),
    VoiceEntry("flite", "kal16", "train", "pocketsphinx-aligned", "same speaker as festival kal_diphone"),
    VoiceEntry("flite", "awb", "train", "pocketsphinx-aligned", "Scottish male"),
    VoiceEntry("flite", "rms", "train", "pocketsphinx-aligned", "US male"),
    VoiceEntry("flite", "slt", "held-out", "pocketsphinx-aligned", "same speaker as festival cmu_us_slt_arctic_hts"),
    VoiceEntry("espeak-ng", "en-us", "train", "pocketsphinx-aligned", "formant synthesis"),
    VoiceEntry("espeak-ng", "en-gb", "train", "pocketsphinx-aligned", "formant synthesis"),
    VoiceEntry("espeak-ng", "en-gb-scotland", "train", "pocketsphinx-aligned", "formant synthesis"),
    VoiceEntry("espeak-ng", "en-us+f3", "held-out", "pocketsphinx-aligned", "formant synthesis, female variant"),
    # female train variants (issue 9): f1, f2, f4 of the train bases en-us and en-gb. Not f3 on any base (the
    # variant of the held-out en-us+f3) and no variant of the held-out en-gb-x-rp: a judgement call, kept away.
    *(
        VoiceEntry(
            "espeak-ng",
            f"{base}+{variant}",
            "train",
            "pocketsphinx-aligned",
            f"formant synthesis, female variant {variant} of the train voice {base}",
        )  # fmt: skip
        for base in ("en-us", "en-gb")
        for variant in ("f1", "f2", "f4")
    ),
    VoiceEntry("espeak-ng", "en-gb-x-rp", "held-out", "pocketsphinx-aligned", "formant synthesis"),
    VoiceEntry("mbrola", "any (us1, us2, us3, en1, ...)", "held-out", "exact", "evaluation only: never train or tune"),
)


def librispeech_split(speaker_id: str | int) -> str:
    """train, val or test for a LibriSpeech speaker id, by hash (see the module docstring)."""
    bucket = int(hashlib.sha256(f"librispeech:{int(speaker_id)}".encode()).hexdigest()[:8], 16) % 100
    return "train" if bucket < 80 else "val" if bucket < 90 else "test"


def librispeech_speakers(root: Path) -> list[str]:
    """Speaker ids of the LibriSpeech files under `root` (file names SPEAKER-CHAPTER-UTTERANCE.flac), sorted."""
    ids = {match.group(1) for path in root.rglob("*.flac") if (match := re.match(r"(\d+)-\d+-\d+$", path.stem))}
    return sorted(ids, key=int)


def voice_split_entries(librispeech_root: Path | None) -> list[VoiceEntry]:
    entries = [VoiceEntry("grid-s1", "all clips", "split.tsv", "pocketsphinx-aligned", "each clip as in split.tsv")]
    entries.extend(SYNTHETIC_VOICES)
    if librispeech_root is not None:
        entries.extend(
            VoiceEntry("librispeech", speaker, librispeech_split(speaker), "pocketsphinx-recognised")
            for speaker in librispeech_speakers(librispeech_root)
        )
    return entries


def format_voice_split(entries: list[VoiceEntry]) -> str:
    buffer = io.StringIO()
    buffer.write("# The fixed split by speaker and by voice (phones/voice_split.py). MBROLA: evaluation only.\n")
    writer = csv.writer(buffer, delimiter="\t", lineterminator="\n")
    writer.writerow(["corpus", "voice", "split", "timings", "note"])
    for entry in entries:
        writer.writerow([entry.corpus, entry.voice, entry.split, entry.timings, entry.note])
    return buffer.getvalue()


def write_voice_split(path: Path, librispeech_root: Path | None) -> None:
    from speechface_training.atomic import write_text_atomic

    write_text_atomic(path, format_voice_split(voice_split_entries(librispeech_root)))


def split_of(corpus: str, voice: str) -> str:
    """The split of a synthetic voice or LibriSpeech speaker; raises KeyError naming the table to extend."""
    if corpus == "librispeech":
        return librispeech_split(voice)
    for entry in SYNTHETIC_VOICES:
        if entry.corpus == corpus and entry.voice == voice:
            return entry.split
    raise KeyError(f"{corpus} voice {voice!r} is not in the split: add it to phones/voice_split.py first")


def voices_in(engine: str, split: str) -> list[str]:
    """The voices of `engine` (festival, flite, espeak-ng) in `split` ('train' or 'held-out')."""
    return [entry.voice for entry in SYNTHETIC_VOICES if entry.corpus == engine and entry.split == split]


def festival_voices_in(split: str) -> list[str]:
    """Festival voices (exact timings) in `split` ('train' or 'held-out')."""
    return voices_in("festival", split)
