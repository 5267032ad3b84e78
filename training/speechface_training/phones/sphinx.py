"""pocketsphinx (v5, its wheel's US-English acoustic model and CMUdict): phone alignment of known words, and
recognition followed by alignment when the words are unknown.

Alignment runs the two passes pocketsphinx documents: a word-level pass over the given words, then a sub-word
pass that gives each phone its frames (10 ms each). Audio is resampled to 16 kHz (the acoustic model's rate)
with the features package's resampler and quantised to 16-bit.

Recognition confidence: pocketsphinx's word posteriors come out as 1.0 here and the acoustic score per frame
hardly separates right from wrong phones (on the Festival voices, keeping phones scoring ≥ −12 lifted the share
that are right from 79 % to 86 % but kept a fifth of them), so a recognised word counts as confident when enough of
its aligned phones agree with a free phone loop (`phone_loop`) at their midpoints: two searches that share the
acoustic model but not the words. The threshold is measured on the Festival voices (training/README.md).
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
# Dither added before quantising, in 16-bit steps (std), far below any speech. pocketsphinx's phone pass fails now
# and then on one exact input ("Failed to stop utterance processing") and succeeds on the same audio with other
# noise, so an alignment that fails is retried with the next seed; fixed seeds keep every result deterministic.
DITHER_LSB = 1.0
DITHER_SEEDS = (0, 1, 2, 3)
# Silence added before and after the audio for alignment, seconds: speech that starts or ends at the first or last
# sample (espeak-ng) otherwise loses its last words without an error. Times are shifted back afterwards.
ALIGN_PAD_S = 0.3


class AlignmentError(RuntimeError):
    """Audio or words pocketsphinx cannot align; the message names the problem and the fix."""


@dataclass(frozen=True)
class AlignedPhone:
    segment: PhoneSegment
    score_per_frame: float  # acoustic log-likelihood per 10 ms frame (pocketsphinx's log base), higher is better
    word_index: int  # which word of the alignment (silences count as words) it belongs to


def _pcm16(samples: np.ndarray, sample_rate_hz: float, *, seed: int = DITHER_SEEDS[0], pad_s: float = 0.0) -> bytes:
    from speechface_training.features import resample_to_rate

    signal = np.asarray(samples, dtype=np.float64)
    if signal.ndim != 1 or signal.size == 0:
        raise AlignmentError(f"audio must be mono (N,) with samples, got shape {signal.shape}")
    if sample_rate_hz != SPHINX_RATE_HZ:
        signal = resample_to_rate(signal, sample_rate_hz, SPHINX_RATE_HZ)
    pad = np.zeros(int(round(pad_s * SPHINX_RATE_HZ)))
    signal = np.concatenate([pad, signal, pad])
    dither = np.random.default_rng(seed).normal(0.0, DITHER_LSB, signal.shape)  # (M,) 16-bit steps
    return np.clip(signal * 32767.0 + dither, -32768, 32767).round().astype("<i2").tobytes()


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
    """Forced phone alignment of the known `words` (lower case, in CMUdict) to mono audio (N,) at any rate.
    Raises AlignmentError when pocketsphinx fails on every dither seed or leaves out a word."""
    if not words:
        raise AlignmentError("no words to align: give the sentence spoken in the audio")
    duration_s = len(samples) / sample_rate_hz
    error: AlignmentError | None = None
    for seed in DITHER_SEEDS:
        try:
            pcm = _pcm16(samples, sample_rate_hz, seed=seed, pad_s=ALIGN_PAD_S)
            phones = _unpad(_align_pcm(_decoder(), pcm, list(words)), duration_s)
        except AlignmentError as failure:
            if "not in CMUdict" in str(failure):
                raise
            error = failure
            continue
        words_by_index = {phone.word_index: phone.segment.word for phone in phones}  # in order of appearance
        aligned_words = [word for word in words_by_index.values() if word]
        if aligned_words != list(words):
            raise AlignmentError(f"pocketsphinx aligned {aligned_words}, not the {len(words)} words given")
        return phones
    assert error is not None
    raise error


def _unpad(phones: list[AlignedPhone], duration_s: float) -> list[AlignedPhone]:
    """Times shifted back by ALIGN_PAD_S and clipped to [0, duration_s]; phones left with no time dropped."""
    shifted = []
    for phone in phones:
        start_s = min(max(phone.segment.start_s - ALIGN_PAD_S, 0.0), duration_s)
        end_s = min(max(phone.segment.end_s - ALIGN_PAD_S, 0.0), duration_s)
        if end_s > start_s:
            segment = PhoneSegment(round(start_s, 5), round(end_s, 5), phone.segment.phone, phone.segment.word)
            shifted.append(AlignedPhone(segment, phone.score_per_frame, phone.word_index))
    return shifted


def recognize_words(samples: np.ndarray, sample_rate_hz: float) -> list[str]:
    """The words pocketsphinx's default language model hears in mono audio (N,), pronunciation variants folded."""
    decoder = _decoder()
    _decode_once(decoder, _pcm16(samples, sample_rate_hz))
    words = [re.sub(r"\(\d+\)$", "", segment.word) for segment in decoder.seg()]
    return [word for word in words if not (word.startswith("<") or word.startswith("[") or word.startswith("+"))]


def phone_loop(samples: np.ndarray, sample_rate_hz: float) -> list[PhoneSegment]:
    """Phones pocketsphinx hears with no words at all (its phone language model, `allphone` search): an
    independent second opinion on a word alignment."""
    import os

    from pocketsphinx import get_model_path

    decoder = _decoder(allphone=os.path.join(get_model_path(), "en-us", "en-us-phone.lm.bin"))
    _decode_once(decoder, _pcm16(samples, sample_rate_hz))
    segments = [
        PhoneSegment(seg.start_frame / FRAME_RATE_HZ, (seg.end_frame + 1) / FRAME_RATE_HZ, normalize_phone(seg.word))
        for seg in decoder.seg()
        if seg.end_frame >= seg.start_frame
    ]
    return merge_silences(segments)


def confident_phones(
    phones: Sequence[AlignedPhone], loop: Sequence[PhoneSegment], *, min_agreement: float
) -> list[PhoneSegment]:
    """The phones of words where at least `min_agreement` of the aligned phones have the phone loop's label at
    their midpoint, plus the silences; other words are left out (a gap means "unknown")."""
    from speechface_training.phones.agreement import label_at

    words: dict[int, list[AlignedPhone]] = {}
    for phone in phones:
        words.setdefault(phone.word_index, []).append(phone)
    kept: list[PhoneSegment] = []
    for group in words.values():
        if all(phone.segment.phone == SILENCE for phone in group):
            kept.extend(phone.segment for phone in group)
            continue
        agree = [label_at(loop, phone.segment.midpoint_s) == phone.segment.phone for phone in group]
        if sum(agree) >= min_agreement * len(agree):
            kept.extend(phone.segment for phone in group)
    return merge_silences(kept)
