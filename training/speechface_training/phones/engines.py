"""flite and espeak-ng voices: sentences → WAV + phone timings aligned by pocketsphinx from the known text.

Neither engine reports phone times (flite's `-ps` lists phones without times; espeak-ng's `--pho` needs an MBROLA
voice), so their timings are pocketsphinx's (`sphinx.align_words`; on Festival speech its median boundary error is
about 11 ms): good enough to train on, not exact. Layout and caching as festival.py: OUT/ENGINE-VOICE/ID.wav and
ID.tsv, the TSV written last and atomically. The split (voice_split.py) says which voices are train.
"""

from __future__ import annotations

import shutil
import subprocess
from collections.abc import Sequence
from pathlib import Path

from speechface_training.atomic import replace_atomic
from speechface_training.phones.festival import SETUP_HINT, Sentence, SynthesisError
from speechface_training.phones.sphinx import AlignmentError, align_words, normalize_words
from speechface_training.phones.timing import PhoneSegment, merge_silences, write_phone_tsv

ENGINES = ("flite", "espeak-ng")
ENGINE_TIMEOUT_S = 60.0  # one sentence


def flite_voices() -> tuple[str, ...]:
    """flite's built-in voices (`flite -lv`); flite falls back to its default voice, silently, for any other name."""
    executable = shutil.which("flite")
    if executable is None:
        raise SynthesisError(f"flite is not installed: {SETUP_HINT}")
    output = subprocess.run([executable, "-lv"], capture_output=True, timeout=ENGINE_TIMEOUT_S, check=False).stdout
    return tuple(output.decode("utf-8", "replace").partition(":")[2].split())


def _command(engine: str, voice: str, text: str, wav_path: Path) -> list[str]:
    executable = shutil.which(engine)
    if executable is None:
        raise SynthesisError(f"{engine} is not installed: {SETUP_HINT}")
    if engine == "flite":
        if voice not in flite_voices():
            raise SynthesisError(f"flite has no voice {voice!r} (it has {', '.join(flite_voices())})")
        return [executable, "-voice", voice, "-t", text, "-o", str(wav_path)]
    if engine == "espeak-ng":
        return [executable, "-v", voice, "-w", str(wav_path), text]
    raise SynthesisError(f"unknown engine {engine!r}: use one of {', '.join(ENGINES)}")


def synthesize_aligned(engine: str, voice: str, text: str, wav_path: Path) -> list[PhoneSegment]:
    """Speak `text` with `engine`'s `voice` into wav_path (atomically) and align its phones with pocketsphinx."""
    import soundfile

    if voice.startswith("mb-") or "mbrola" in voice:
        raise SynthesisError(f"{voice!r} is an MBROLA voice: evaluation only, never synthesised for training")
    wav_path.parent.mkdir(parents=True, exist_ok=True)
    partial = wav_path.with_name(f".{wav_path.stem}.partial.wav")
    result = subprocess.run(
        _command(engine, voice, text, partial), capture_output=True, timeout=ENGINE_TIMEOUT_S, check=False
    )
    detail = result.stderr.decode("utf-8", "replace").strip()
    if result.returncode != 0 or not partial.is_file() or partial.stat().st_size <= 44 or detail:
        partial.unlink(missing_ok=True)
        raise SynthesisError(f"{engine} voice {voice!r} spoke nothing ({detail or result.returncode}): check the name")
    samples, sample_rate_hz = soundfile.read(str(partial), dtype="float64", always_2d=False)
    try:
        aligned = align_words(samples, sample_rate_hz, normalize_words(text))
    except AlignmentError:
        partial.unlink(missing_ok=True)
        raise
    segments = merge_silences(phone.segment for phone in aligned)
    replace_atomic(partial, wav_path)
    return segments


def synthesize_aligned_corpus(
    sentences: Sequence[Sentence], engine: str, voice: str, out_dir: Path, *, progress: bool = True
) -> list[tuple[Path, Path]]:
    """Each sentence into out_dir/ENGINE-VOICE/ID.wav + ID.tsv, skipping those done; (wav, tsv) in order.

    A sentence pocketsphinx cannot align (the voice said something else, or too unclearly) is left out, with its
    reason in ID.refused so that a resumed run does not try it again; the others go on."""
    from speechface_training.atomic import write_text_atomic
    from speechface_training.progress import progress_bar

    voice_dir = out_dir / f"{engine}-{voice}"
    done = []
    for sentence in progress_bar(sentences, desc=f"{engine} {voice}", unit="sentence", enabled=progress):
        wav_path, tsv_path = voice_dir / f"{sentence.sentence_id}.wav", voice_dir / f"{sentence.sentence_id}.tsv"
        refused_path = voice_dir / f"{sentence.sentence_id}.refused"
        if refused_path.is_file():
            continue
        if not (wav_path.is_file() and tsv_path.is_file()):
            try:
                segments = synthesize_aligned(engine, voice, sentence.text, wav_path)
            except AlignmentError as error:
                write_text_atomic(refused_path, f"{sentence.text}\t{error}\n")
                continue
            write_phone_tsv(tsv_path, segments)
        done.append((wav_path, tsv_path))
    return done
