"""Recorded speech aligned into phone timing TSVs, cached and resumable (one TSV per clip, written atomically;
clips whose TSV exists are skipped).

- GRID s1: the sentence is the words of `align/CLIP.align` (GRID's own word timings, silences left out); the
  audio is the clip's mp4, decoded with ffmpeg (video/decode.py).
- LibriSpeech: no transcripts, so pocketsphinx recognises the words, aligns them, and only the phones of
  confident words are kept (sphinx.confident_phones).
- Festival check: the Festival sentences aligned from their text, to measure the aligner against exact timings.
"""

from __future__ import annotations

import tempfile
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np

from speechface_training.engine import EngineSettings, run_tasks
from speechface_training.phones.agreement import KeptAgreement, kept_agreement
from speechface_training.phones.sphinx import (
    AlignedPhone,
    align_words,
    confident_phones,
    normalize_words,
    phone_loop,
    recognize_words,
)
from speechface_training.phones.timing import PhoneSegment, merge_silences, write_phone_tsv

GRID_SILENCE_WORDS = frozenset({"sil", "sp"})
# Share of a recognised word's phones that must agree with the phone loop for the word to be kept (LibriSpeech).
# Measured on the Festival voices by recognition (training/README.md): keeping every recognised phone, 79-80 % are
# right; at 0.5, about 86 % are right and half of the phones are kept; stricter thresholds gain little.
MIN_WORD_AGREEMENT = 0.5


def grid_words(align_path: Path) -> list[str]:
    """The spoken words of a GRID .align file (lines 'START END WORD'), silences left out."""
    words = []
    for line in align_path.read_text(encoding="utf-8").splitlines():
        parts = line.split()
        if len(parts) == 3 and parts[2].lower() not in GRID_SILENCE_WORDS:
            words.append(parts[2].lower())
    return words


def grid_clip_phones(clip_path: Path, align_path: Path) -> list[PhoneSegment]:
    from speechface_training.video.decode import extract_audio

    with tempfile.TemporaryDirectory() as folder:
        samples, sample_rate_hz = extract_audio(clip_path, Path(folder) / "audio.wav")
    phones = align_words(samples, sample_rate_hz, grid_words(align_path))
    return merge_silences(phone.segment for phone in phones)


def recognised_alignment(samples: np.ndarray, sample_rate_hz: float) -> list[AlignedPhone]:
    """Recognise the words of mono audio (N,), then align them: every phone with its score (none if no words)."""
    words = recognize_words(samples, sample_rate_hz)
    return align_words(samples, sample_rate_hz, words) if words else []


def recognised_confident_phones(
    samples: np.ndarray, sample_rate_hz: float, *, min_agreement: float = MIN_WORD_AGREEMENT
) -> list[PhoneSegment]:
    """Recognise, align, and keep the words that the phone loop agrees with (mono audio (N,) at any rate)."""
    aligned = recognised_alignment(samples, sample_rate_hz)
    if not aligned:
        return []
    return confident_phones(aligned, phone_loop(samples, sample_rate_hz), min_agreement=min_agreement)


def librispeech_phones(audio_path: Path) -> list[PhoneSegment]:
    import soundfile

    samples, sample_rate_hz = soundfile.read(str(audio_path), dtype="float64", always_2d=False)
    return recognised_confident_phones(samples, sample_rate_hz)


def librispeech_train_corpus(root: Path, alignments_dir: Path) -> list[tuple[Path, list[PhoneSegment]]]:
    """(flac path, confident phones) of every `align --librispeech` TSV in `alignments_dir` whose audio is under
    `root`, in name order: the LibriSpeech corpus of `phonetic` (gaps in a TSV stay unknown).

    Raises ValueError naming the speakers when a TSV is of a speaker that phones/voice_split.py does not put in
    `train` (the val and test speakers are for tuning and the unseen table), or when its audio is missing."""
    from speechface_training.phones.timing import read_phone_tsv
    from speechface_training.phones.voice_split import librispeech_split

    audio = {path.stem: path for path in Path(root).rglob("*.flac")}
    tsvs = sorted(Path(alignments_dir).glob("*.tsv"))
    not_train = sorted({t.stem.split("-")[0] for t in tsvs if librispeech_split(t.stem.split("-")[0]) != "train"})
    if not_train:
        shown = ", ".join(not_train[:5])
        raise ValueError(f"{alignments_dir} has alignments of LibriSpeech speakers outside the train split "
                         f"({shown}): align only `--splits train` into the training folder")  # fmt: skip
    missing = [t.stem for t in tsvs if t.stem not in audio]
    if missing:
        raise ValueError(f"no audio under {root} for {len(missing)} alignments ({missing[0]}, ...): "
                         "give the LibriSpeech folder they were aligned from")  # fmt: skip
    return [(audio[t.stem], read_phone_tsv(t)) for t in tsvs]


def _align_one(aligner: Callable[[], list[PhoneSegment]]) -> tuple[list[PhoneSegment] | None, str | None]:
    """Task: (segments, None), or (None, the reason) when pocketsphinx refuses the clip."""
    from speechface_training.phones.sphinx import AlignmentError

    try:
        return aligner(), None
    except AlignmentError as error:
        return None, str(error)


def align_cached(
    items: Sequence[tuple[str, Callable[[], list[PhoneSegment]]]],
    out_dir: Path,
    *,
    desc: str,
    progress: bool = True,
    engine: EngineSettings | None = None,
) -> tuple[int, int, list[str]]:
    """Run each (name, aligner) whose out_dir/NAME.tsv is missing; returns (aligned now, cached, failures).

    `engine` (default serial) runs the aligners, which must then be picklable (a `functools.partial` of a module
    function); this process writes each TSV as it arrives, atomically, so an interrupted run resumes."""
    from speechface_training.progress import progress_bar

    todo = [(name, aligner) for name, aligner in items if not (out_dir / f"{name}.tsv").is_file()]
    cached = len(items) - len(todo)
    aligned, failures = 0, {}
    tasks = run_tasks(_align_one, [aligner for _, aligner in todo], engine=engine or EngineSettings())
    with progress_bar(total=len(items), initial=cached, desc=desc, unit="clip", enabled=progress) as bar:
        try:
            for index, (segments, error) in tasks:
                name = todo[index][0]
                bar.update(1)
                if error is not None:
                    failures[index] = f"{name}: {error}"
                elif segments:
                    write_phone_tsv(out_dir / f"{name}.tsv", segments)
                    aligned += 1
                else:
                    failures[index] = f"{name}: nothing confident to keep"
        finally:
            tasks.close()
    return aligned, cached, [failures[index] for index in sorted(failures)]


def festival_alignment_check(
    corpus: Sequence[tuple[Path, list[PhoneSegment], str]],
) -> tuple[list[list[PhoneSegment]], list[list[PhoneSegment]], np.ndarray, list[str]]:
    """Align each Festival sentence (wav, exact phones, text) from its text: (exact phones, aligned phones,
    (P,) per-phone acoustic scores per frame, the sentences pocketsphinx failed to align)."""
    import soundfile

    from speechface_training.phones.sphinx import AlignmentError

    exact, aligned, scores, failed = [], [], [], []
    for wav_path, segments, text in corpus:
        samples, sample_rate_hz = soundfile.read(str(wav_path), dtype="float64", always_2d=False)
        try:
            phones = align_words(samples, sample_rate_hz, normalize_words(text))
        except AlignmentError:
            failed.append(wav_path.stem)
            continue
        exact.append(segments)
        aligned.append(merge_silences(phone.segment for phone in phones))
        scores.extend(phone.score_per_frame for phone in phones)
    return exact, aligned, np.asarray(scores), failed


def festival_recognition_check(corpus: Sequence[tuple[Path, list[PhoneSegment], str]]) -> dict[str, KeptAgreement]:
    """The LibriSpeech path (recognise, align, keep confident words) on Festival sentences with exact timings:
    {"all words": ..., "confident words": ...} precision and coverage of the kept phones."""
    import soundfile

    from speechface_training.phones.sphinx import AlignmentError

    exact, aligned, loops = [], [], []
    for wav_path, segments, _ in corpus:
        samples, sample_rate_hz = soundfile.read(str(wav_path), dtype="float64", always_2d=False)
        try:
            phones = recognised_alignment(samples, sample_rate_hz)
        except AlignmentError:
            phones = []  # nothing kept from this sentence: it counts against coverage
        exact.append(segments)
        aligned.append(phones)
        loops.append(phone_loop(samples, sample_rate_hz))
    return {
        name: kept_agreement(
            exact, [confident_phones(a, loop, min_agreement=threshold) for a, loop in zip(aligned, loops, strict=True)]
        )
        for name, threshold in (("all words", 0.0), ("confident words", MIN_WORD_AGREEMENT))
    }
