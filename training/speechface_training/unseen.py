"""The unseen evaluation set (issue 9): only voices and speakers that phones/voice_split.py holds out.

- Synthetic voices, all speaking the same sentences (`closure-sentences.tsv` then `eval-sentences.tsv`, 32 in all),
  so that their mean and range of mouth opening compare: Festival `ked_diphone` and `cmu_us_slt_arctic_hts` (exact
  phone times from the Segment relation), flite `slt` and espeak-ng `en-us+f3` and `en-gb-x-rp` (phones aligned by
  pocketsphinx from the known text, `phones/engines.py`). flite and espeak-ng end within ~0.15 s of the last phone,
  so each utterance's last pause is padded with digital silence to `TRAILING_PAUSE_S` (Festival's own 0.6 s) for
  the rest measurement. MBROLA voices (held-out only) are listed by `mbrola_voices`; none is installed here.
- LibriSpeech sample speakers of the `test` split (by the hash of their id): words recognised by pocketsphinx,
  aligned, and only confident words kept (`phones/corpora.librispeech_phones`, the `align --librispeech` path), so
  their phones are noisy (about one in six wrong on Festival speech) and cover part of each utterance. Cached,
  resumable: one TSV per utterance in the alignment folder. Gaps between kept words are "unknown"; the silences
  pocketsphinx found are kept, so pauses of ≥ 0.3 s give a rest residual in real recorded pauses (room noise,
  breaths), not in digital silence.
Every voice is checked against the split before it is used: a voice that training may see raises.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import partial
from pathlib import Path

from speechface_training.closure_eval import VoiceCorpus
from speechface_training.phones.festival import TRAILING_SILENCE_S, Sentence, read_sentences
from speechface_training.phones.voice_split import SYNTHETIC_VOICES, librispeech_split, split_of

REFERENCE = Path(__file__).resolve().parent / "reference"
UNSEEN_SENTENCE_FILES = (REFERENCE / "closure-sentences.tsv", REFERENCE / "eval-sentences.tsv")
TRAILING_PAUSE_S = TRAILING_SILENCE_S  # 0.6 s, as Festival's synthesis appends
MBROLA_DIR = Path("/usr/share/mbrola")
DEFAULT_VOICES_DIR = Path("work/eval-voices")
DEFAULT_LIBRISPEECH_ALIGNMENTS = Path("work/alignments/librispeech-heldout")
LIBRISPEECH_POOL = "librispeech test speakers"
SYNTHETIC_POOL = "all held-out synthetic voices"


class UnseenSetError(ValueError):
    """The unseen set cannot be built; the message names the code, the problem and the fix."""


def unseen_sentences() -> list[Sentence]:
    return [sentence for path in UNSEEN_SENTENCE_FILES for sentence in read_sentences(path)]


def held_out_synthetic_voices() -> list[tuple[str, str]]:
    """(engine, voice) of every held-out synthetic voice in the split that this machine can speak (not MBROLA's
    placeholder entry), in the split's order."""
    return [(e.corpus, e.voice) for e in SYNTHETIC_VOICES if e.split == "held-out" and e.corpus != "mbrola"]


def mbrola_voices(root: Path = MBROLA_DIR) -> list[str]:
    """MBROLA voice folders installed under `root` (e.g. us1); [] when MBROLA is not installed."""
    return sorted(path.name for path in root.iterdir() if path.is_dir()) if root.is_dir() else []


def voice_label(engine: str, voice: str) -> str:
    """Festival voices by their own name (as earlier reports), others ENGINE-VOICE (their cache folder)."""
    return voice if engine == "festival" else f"{engine}-{voice}"


def _require_held_out(corpus: str, voice: str) -> None:
    try:
        split = split_of(corpus, voice)
    except KeyError as error:
        raise UnseenSetError(f"UNSEEN_VOICE_NOT_IN_SPLIT: {error.args[0]}") from error
    if split not in ("held-out", "test"):
        raise UnseenSetError(
            f"UNSEEN_VOICE_NOT_HELD_OUT: {corpus} {voice!r} is in the {split!r} split, so training may have seen it; "
            "evaluate only held-out voices (phones/voice_split.py), or move the voice there before any training"
        )


@dataclass
class UnseenSet:
    synthetic: dict[str, VoiceCorpus] = field(default_factory=dict)  # label → the same sentences
    librispeech: dict[str, VoiceCorpus] = field(default_factory=dict)  # speaker id → confident phones
    librispeech_failures: list[str] = field(default_factory=list)
    description: list[str] = field(default_factory=list)  # one line per part, for the report

    def voices(self) -> dict[str, VoiceCorpus]:
        return {**self.synthetic, **{f"librispeech {s}": c for s, c in self.librispeech.items()}}

    def pools(self) -> dict[str, list[str]]:
        pools = {SYNTHETIC_POOL: list(self.synthetic)} if len(self.synthetic) > 1 else {}
        if self.librispeech:
            pools[LIBRISPEECH_POOL] = [f"librispeech {speaker}" for speaker in self.librispeech]
        return pools


def synthetic_corpora(voices_dir: Path, *, progress: bool = True) -> tuple[dict[str, VoiceCorpus], list[str]]:
    """Each held-out synthetic voice speaking `unseen_sentences()` (cached in voices_dir): {label: corpus}."""
    from speechface_training.phones.engines import synthesize_aligned_corpus
    from speechface_training.phones.festival import synthesize_corpus
    from speechface_training.phones.timing import read_phone_tsv

    sentences = unseen_sentences()
    corpora, lines = {}, []
    for engine, voice in held_out_synthetic_voices():
        _require_held_out(engine, voice)
        if engine == "festival":
            pairs = synthesize_corpus(sentences, voice, voices_dir, progress=progress)
            timings = "exact (Festival Segment relation)"
        else:
            pairs = synthesize_aligned_corpus(sentences, engine, voice, voices_dir, progress=progress)
            timings = "pocketsphinx-aligned from the text"
        label = voice_label(engine, voice)
        corpora[label] = VoiceCorpus([(wav, read_phone_tsv(tsv)) for wav, tsv in pairs], TRAILING_PAUSE_S)
        lines.append(f"{label}: {len(pairs)} sentences, {timings}")
    installed = mbrola_voices()
    lines.append(
        "MBROLA: "
        + (
            f"installed ({', '.join(installed)}) but not spoken by this evaluation yet"
            if installed
            else "none installed"
        )
    )
    return corpora, lines


def librispeech_corpora(
    root: Path, alignments_dir: Path, *, max_utterances: int | None = None, progress: bool = True
) -> tuple[dict[str, VoiceCorpus], list[str], list[str]]:
    """The `test`-split speakers of the LibriSpeech folder `root`, aligned into `alignments_dir` (resumable):
    ({speaker: corpus}, the utterances that gave nothing, a description line)."""
    from speechface_training.atomic import write_text_atomic
    from speechface_training.phones.corpora import align_cached, librispeech_phones
    from speechface_training.phones.timing import read_phone_tsv

    if not root.is_dir():
        raise UnseenSetError(f"UNSEEN_LIBRISPEECH_MISSING: no folder {root}: pass the LibriSpeech sample's folder")
    files = sorted(path for path in root.rglob("*.flac") if librispeech_split(path.stem.split("-")[0]) == "test")
    files = files[:max_utterances] if max_utterances else files
    if not files:
        raise UnseenSetError(f"UNSEEN_LIBRISPEECH_EMPTY: no .flac of a test-split speaker under {root}")
    # An utterance pocketsphinx failed on is marked NAME.failed (with the reason) and not tried again on resume.
    failed = [path for path in files if (alignments_dir / f"{path.stem}.failed").is_file()]
    todo = [path for path in files if path not in failed]
    items = [(path.stem, partial(librispeech_phones, path)) for path in todo]
    _, _, failures = align_cached(items, alignments_dir, desc="align", progress=progress)
    for failure in failures:
        name, _, reason = failure.partition(": ")
        write_text_atomic(alignments_dir / f"{name}.failed", reason + "\n")
    failures += [f"{path.stem}: {(alignments_dir / f'{path.stem}.failed').read_text().strip()}" for path in failed]
    corpora: dict[str, list] = {}
    for path in files:
        tsv = alignments_dir / f"{path.stem}.tsv"
        if tsv.is_file():
            corpora.setdefault(str(int(path.stem.split("-")[0])), []).append((path, read_phone_tsv(tsv)))
    kept = sum(len(items) for items in corpora.values())
    line = (
        f"LibriSpeech test split: {len(corpora)} speakers, {kept} of {len(files)} utterances with confident phones "
        "(pocketsphinx recognition + alignment, confident words only)"
    )
    return {speaker: VoiceCorpus(items) for speaker, items in corpora.items()}, failures, [line]


def unseen_set(
    voices_dir: Path, librispeech_root: Path | None, alignments_dir: Path, *, progress: bool = True
) -> UnseenSet:
    synthetic, lines = synthetic_corpora(voices_dir, progress=progress)
    result = UnseenSet(synthetic=synthetic, description=lines)
    if librispeech_root is not None:
        result.librispeech, result.librispeech_failures, more = librispeech_corpora(
            librispeech_root, alignments_dir, progress=progress
        )
        result.description += more
    return result
