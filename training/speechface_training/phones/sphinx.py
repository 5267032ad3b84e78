"""pocketsphinx (v5, its wheel's US-English acoustic model and CMUdict): phone alignment of known words, and
recognition followed by alignment when the words are unknown.

Alignment runs the two passes pocketsphinx documents: a word-level pass over the given words, then a sub-word
pass that gives each phone its frames (10 ms each). Audio is resampled to 16 kHz (the acoustic model's rate)
with the features package's resampler and quantised to 16-bit.

Recognition confidence: pocketsphinx's word posteriors come out as 1.0 without a lattice rescoring pass, so a
recognised word counts as confident when the forced alignment of the recognised text gives its phones an
acoustic score per frame no worse than `min_score_per_frame` (log-likelihood in pocketsphinx's log base; the
default was chosen on the Festival voices, see `agreement.py`) and it lasts at least 2 frames a phone.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from speechface_training.phones.timing import SILENCE, PhoneSegment, merge_silences, normalize_phone

SPHINX_RATE_HZ = 16000  # the en-us acoustic model's sample rate
FRAME_RATE_HZ = 100  # pocketsphinx's frames per second (10 ms step)
FRAME_S = 1.0 / FRAME_RATE_HZ


class AlignmentError(RuntimeError):
    """Audio or words pocketsphinx cannot align; the message names the problem and the fix."""


@dataclass(frozen=True)
class AlignedPhone:
    segment: PhoneSegment
    score_per_frame: float  # acoustic log-likelihood per 10 ms frame (pocketsphinx's log base), higher is better
    word_index: int  # which word of the alignment (silences count as words) it belongs to


def _pcm16(samples: np.ndarray, sample_rate_hz: float) -> bytes:
    from speechface_training.features import resample_to_rate

    signal = np.asarray(samples, dtype=np.float64)
    if signal.ndim != 1 or signal.size == 0:
        raise AlignmentError(f"audio must be mono (N,) with samples, got shape {signal.shape}")
    if sample_rate_hz != SPHINX_RATE_HZ:
        signal = resample_to_rate(signal, sample_rate_hz, SPHINX_RATE_HZ)
    return (np.clip(signal, -1.0, 1.0) * 32767.0).round().astype("<i2").tobytes()


def _decoder(**options):
    from pocketsphinx import Decoder

    return Decoder(samprate=SPHINX_RATE_HZ, loglevel="FATAL", **options)


def normalize_words(text: str) -> list[str]:
    """Lower-case words of `text`, punctuation dropped (apostrophes kept: CMUdict has "they've")."""
    return [word for word in re.sub(r"[^a-z' ]+", " ", text.lower()).split() if word.strip("'")]


def _decode_once(decoder, pcm: bytes) -> None:
    decoder.start_utt()
    decoder.process_raw(pcm, full_utt=True)
    decoder.end_utt()


def _align_pcm(decoder, pcm: bytes, words: Sequence[str]) -> list[AlignedPhone]:
    missing = [word for word in words if decoder.lookup_word(word) is None]
    if missing:
        raise AlignmentError(f"words not in CMUdict: {', '.join(missing)}; spell them as dictionary words")
    try:
        decoder.set_align_text(" ".join(words))
        _decode_once(decoder, pcm)  # pass 1: where the words are
        if decoder.hyp() is None:
            raise AlignmentError("pocketsphinx found no alignment of these words to this audio: check the text")
        decoder.set_alignment()
        _decode_once(decoder, pcm)  # pass 2: where their phones are
        alignment = decoder.get_alignment()
    except RuntimeError as error:
        raise AlignmentError(f"pocketsphinx could not align the words: {error}") from error
    phones = []
    for word_index, word in enumerate(alignment):
        word_name = re.sub(r"\(\d+\)$", "", word.name)
        for phone in word:
            frames = max(1, int(phone.duration))
            name = normalize_phone(phone.name)
            segment = PhoneSegment(
                phone.start / FRAME_RATE_HZ,
                (phone.start + frames) / FRAME_RATE_HZ,
                name,
                "" if name == SILENCE else word_name.lower(),
            )
            phones.append(AlignedPhone(segment, float(phone.score) / frames, word_index))
    return phones


def align_words(samples: np.ndarray, sample_rate_hz: float, words: Sequence[str]) -> list[AlignedPhone]:
    """Forced phone alignment of the known `words` (lower case, in CMUdict) to mono audio (N,) at any rate."""
    if not words:
        raise AlignmentError("no words to align: give the sentence spoken in the audio")
    return _align_pcm(_decoder(), _pcm16(samples, sample_rate_hz), list(words))


def recognize_words(samples: np.ndarray, sample_rate_hz: float) -> list[str]:
    """The words pocketsphinx's default language model hears in mono audio (N,), pronunciation variants folded."""
    decoder = _decoder()
    _decode_once(decoder, _pcm16(samples, sample_rate_hz))
    words = [re.sub(r"\(\d+\)$", "", segment.word) for segment in decoder.seg()]
    return [word for word in words if not (word.startswith("<") or word.startswith("[") or word.startswith("+"))]


def confident_phones(
    phones: Sequence[AlignedPhone], *, min_score_per_frame: float, min_frames_per_phone: int = 2
) -> list[PhoneSegment]:
    """The phones of words whose every phone scores ≥ `min_score_per_frame` and lasts ≥ `min_frames_per_phone`
    frames, plus the silences; the rest is left out (a gap means "unknown")."""
    words: dict[int, list[AlignedPhone]] = {}
    for phone in phones:
        words.setdefault(phone.word_index, []).append(phone)
    kept: list[PhoneSegment] = []
    for group in words.values():
        is_silence = all(phone.segment.phone == SILENCE for phone in group)
        confident = all(
            phone.score_per_frame >= min_score_per_frame
            and phone.segment.end_s - phone.segment.start_s >= min_frames_per_phone * FRAME_S - 1e-9
            for phone in group
        )
        if is_silence or confident:
            kept.extend(phone.segment for phone in group)
    return merge_silences(kept)
