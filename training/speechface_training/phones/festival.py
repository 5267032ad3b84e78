"""Festival voices: sentences → WAV + exact phone timings, cached and resumable.

Festival's `Segment` relation holds every phone it synthesised with its end time in seconds; the phone starts
where the one before ended (the first at 0). Those are the timings of the samples it wrote, not an alignment:
exact by construction. One `festival --pipe` per sentence; the WAV goes through a temporary file and the TSV is
written last, atomically, so a sentence counts as done only when both exist (a killed run resumes where it was).

Layout under OUT: OUT/VOICE/SENTENCE_ID.wav (16-bit PCM at the voice's own rate) and OUT/VOICE/SENTENCE_ID.tsv
(timing.py's columns).
"""

from __future__ import annotations

import shutil
import subprocess
from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

from speechface_training.atomic import replace_atomic
from speechface_training.phones.timing import SILENCE, PhoneSegment, normalize_phone, read_phone_tsv, write_phone_tsv

FESTIVAL_TIMEOUT_S = 120.0  # one sentence; Festival takes well under a second on any voice
# Digital silence appended to every sentence, with its SIL segment extended to match: Festival ends on a pause of
# about 0.2 s, too short to see whether the mouth comes to rest (closure.py scores pauses of >= 0.3 s).
TRAILING_SILENCE_S = 0.6
SETUP_HINT = "run scripts/setup-system.sh (Debian: festival festvox-kallpc16k festvox-kdlpc16k festvox-us-slt-hts)"


class SynthesisError(RuntimeError):
    """Festival missing, a voice not installed, or a sentence it could not speak; the message says the fix."""


@dataclass(frozen=True)
class Sentence:
    sentence_id: str  # file stem: letters, digits, '-', '_'
    text: str


def require_festival() -> str:
    path = shutil.which("festival")
    if path is None:
        raise SynthesisError(f"festival is not installed: {SETUP_HINT}")
    return path


def _run_scheme(script: str) -> str:
    result = subprocess.run(
        [require_festival(), "--pipe"],
        input=script.encode("utf-8"),
        capture_output=True,
        timeout=FESTIVAL_TIMEOUT_S,
        check=False,
    )
    output = result.stdout.decode("utf-8", "replace")
    if result.returncode != 0 or "SIOD ERROR" in output or "SIOD ERROR" in result.stderr.decode("utf-8", "replace"):
        detail = (result.stderr.decode("utf-8", "replace") + output).strip().splitlines()
        raise SynthesisError(f"festival failed: {detail[-1] if detail else result.returncode}")
    return output


@lru_cache(maxsize=1)
def installed_voices() -> tuple[str, ...]:
    """The Festival voices installed here, e.g. ('cmu_us_slt_arctic_hts', 'ked_diphone', 'kal_diphone')."""
    output = _run_scheme('(format t "VOICES %l\\n" (voice.list))\n')
    for line in output.splitlines():
        if line.startswith("VOICES ("):
            return tuple(line[len("VOICES (") :].rstrip(")").split())
    raise SynthesisError(f"festival did not list its voices; {SETUP_HINT}")


def _scheme_string(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def synthesize_sentence(text: str, voice: str, wav_path: Path) -> list[PhoneSegment]:
    """Speak `text` with Festival voice `voice` into `wav_path` (atomically); return its phones with exact times."""
    if not text.strip():
        raise SynthesisError("an empty sentence: give some words to speak")
    if voice not in installed_voices():
        raise SynthesisError(
            f"Festival voice {voice!r} is not installed (have {', '.join(installed_voices())}): {SETUP_HINT}"
        )
    wav_path.parent.mkdir(parents=True, exist_ok=True)
    partial = wav_path.with_name(f".{wav_path.stem}.partial.wav")
    script = (
        f"(voice_{voice})\n"
        f"(set! utt (utt.synth (Utterance Text {_scheme_string(text)})))\n"
        '(mapcar (lambda (s) (format t "SEGMENT %s %f %s\\n" (item.name s) (item.feat s "end")'
        ' (item.feat s "R:SylStructure.parent.parent.name")))'
        " (utt.relation.items utt 'Segment))\n"
        f"(utt.save.wave utt {_scheme_string(str(partial))} 'riff)\n"
    )
    try:
        output = _run_scheme(script)
    except SynthesisError:
        partial.unlink(missing_ok=True)
        raise
    if not partial.is_file():
        raise SynthesisError(f"festival wrote no audio for {text!r} with voice {voice!r}; {SETUP_HINT}")
    segments: list[PhoneSegment] = []
    start_s = 0.0
    for line in output.splitlines():
        if not line.startswith("SEGMENT "):
            continue
        _, name, end, word = line.split(maxsplit=3)
        end_s = float(end)
        phone = normalize_phone(name)
        if end_s > start_s:  # Festival can emit zero-length pauses; they carry no time
            segments.append(PhoneSegment(start_s, end_s, phone, "" if phone == SILENCE else word.lower()))
            start_s = end_s
    if not segments:
        partial.unlink(missing_ok=True)
        raise SynthesisError(f"festival gave no phones for {text!r} with voice {voice!r}")
    end_s = _append_silence(partial, TRAILING_SILENCE_S)  # the audio runs a little past the last segment
    if segments[-1].phone == SILENCE:
        segments[-1] = PhoneSegment(segments[-1].start_s, end_s, SILENCE)
    else:
        segments.append(PhoneSegment(segments[-1].end_s, end_s, SILENCE))
    replace_atomic(partial, wav_path)
    return segments


def _append_silence(wav_path: Path, seconds: float) -> float:
    """Append `seconds` of zeros to a 16-bit WAV in place; returns its new duration in seconds."""
    import numpy as np
    import soundfile

    samples, sample_rate_hz = soundfile.read(str(wav_path), dtype="int16", always_2d=False)
    padded = np.concatenate([samples, np.zeros(int(round(seconds * sample_rate_hz)), dtype=np.int16)])
    soundfile.write(str(wav_path), padded, sample_rate_hz, subtype="PCM_16", format="WAV")
    return len(padded) / sample_rate_hz


def synthesize_corpus(
    sentences: Sequence[Sentence], voice: str, out_dir: Path, *, progress: bool = True
) -> list[tuple[Path, Path]]:
    """Each sentence spoken by `voice` into out_dir/voice/ID.wav + ID.tsv, skipping those already done.
    Returns the (wav, tsv) paths in sentence order."""
    from speechface_training.progress import progress_bar

    voice_dir = out_dir / voice
    done: list[tuple[Path, Path]] = []
    for sentence in progress_bar(sentences, desc=f"festival {voice}", unit="sentence", enabled=progress):
        wav_path = voice_dir / f"{sentence.sentence_id}.wav"
        tsv_path = voice_dir / f"{sentence.sentence_id}.tsv"
        if not (wav_path.is_file() and tsv_path.is_file()):
            write_phone_tsv(tsv_path, synthesize_sentence(sentence.text, voice, wav_path))
        done.append((wav_path, tsv_path))
    return done


def read_sentences(path: Path) -> list[Sentence]:
    """A sentence file: one `ID<TAB>text` a line; blank lines and lines starting with '#' are skipped."""
    sentences = []
    for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), start=1):
        if not line.strip() or line.startswith("#"):
            continue
        sentence_id, _, text = line.partition("\t")
        if not text.strip() or not sentence_id.replace("-", "").replace("_", "").isalnum():
            raise SynthesisError(f"{path}:{number}: expected 'ID<TAB>sentence' with ID of letters, digits, - or _")
        sentences.append(Sentence(sentence_id, text.strip()))
    return sentences


def load_voice_corpus(out_dir: Path, voice: str) -> list[tuple[Path, list[PhoneSegment]]]:
    """(wav path, phones) of every finished sentence of `voice` under out_dir, in file-name order."""
    voice_dir = out_dir / voice
    pairs = []
    for tsv_path in sorted(voice_dir.glob("*.tsv")):
        wav_path = tsv_path.with_suffix(".wav")
        if wav_path.is_file():
            pairs.append((wav_path, read_phone_tsv(tsv_path)))
    return pairs
