"""Speak sentences with Festival voices: WAV + exact phone timing TSV per sentence, cached and resumable.

Writes OUT/VOICE/ID.wav and OUT/VOICE/ID.tsv (start_s, end_s, phone, word); sentences already done are skipped.
`--voices held-out` / `train` picks the Festival voices of that side of reference/voice-split.tsv.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from speechface_training.cli import Command

DEFAULT_SENTENCES = Path(__file__).resolve().parent.parent / "reference" / "closure-sentences.tsv"
DEFAULT_VOICES_DIR = Path("work/voices")


def resolve_festival_voices(names: list[str]) -> list[str]:
    """'held-out' / 'train' → the Festival voices of that split; other names pass through."""
    from speechface_training.phones.voice_split import festival_voices_in

    voices: list[str] = []
    for name in names:
        voices.extend(festival_voices_in(name) if name in ("held-out", "train") else [name])
    return voices


def _add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--voices", nargs="+", default=["held-out"], help="Festival voices, or held-out / train")
    parser.add_argument("--sentences", type=Path, default=DEFAULT_SENTENCES, help="ID<TAB>text file")
    parser.add_argument("--out", type=Path, default=DEFAULT_VOICES_DIR, help="cache folder (default work/voices)")


def _run(args: argparse.Namespace) -> int:
    from speechface_training.phones.festival import SynthesisError, read_sentences, synthesize_corpus

    try:
        sentences = read_sentences(args.sentences)
        for voice in resolve_festival_voices(args.voices):
            synthesize_corpus(sentences, voice, args.out)
    except SynthesisError as error:
        print(f"synthesize: {error}")
        return 2
    print(f"synthesize: {len(sentences)} sentences per voice in {args.out}")
    return 0


COMMAND = Command(help=__doc__.strip().splitlines()[0], add_arguments=_add_arguments, run=_run)
