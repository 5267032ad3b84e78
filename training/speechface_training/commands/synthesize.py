"""Speak sentences with Festival (exact phone timings), flite or espeak-ng voices (timings by pocketsphinx).

Writes OUT/VOICE/ID.wav and OUT/VOICE/ID.tsv (start_s, end_s, phone, word) for Festival, OUT/ENGINE-VOICE/... for
the others; sentences already done are skipped. `--voices held-out` / `train` picks the voices of that side of
reference/voice-split.tsv for the chosen --engine.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from speechface_training.cli import Command

DEFAULT_SENTENCES = Path(__file__).resolve().parent.parent / "reference" / "closure-sentences.tsv"
DEFAULT_VOICES_DIR = Path("work/voices")


def resolve_festival_voices(names: list[str], engine: str = "festival") -> list[str]:
    """'held-out' / 'train' → the `engine`'s voices of that split; other names pass through."""
    from speechface_training.phones.voice_split import voices_in

    voices: list[str] = []
    for name in names:
        voices.extend(voices_in(engine, name) if name in ("held-out", "train") else [name])
    return voices


def _add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--engine", choices=("festival", "flite", "espeak-ng"), default="festival", help="synthesiser")
    parser.add_argument("--voices", nargs="+", default=["held-out"], help="voice names, or held-out / train")
    parser.add_argument("--sentences", type=Path, default=DEFAULT_SENTENCES, help="ID<TAB>text file")
    parser.add_argument("--out", type=Path, default=DEFAULT_VOICES_DIR, help="cache folder (default work/voices)")
    parser.add_argument("--grid-sentences", type=Path, default=None, metavar="GRID_DIR",
                        help="instead of --sentences: the words of every other GRID `train` clip (split.tsv, align/), "
                             "ids grid-CLIP: the train voices' text for the `phonetic` models")  # fmt: skip
    parser.add_argument("--max-sentences", type=int, default=None, metavar="N",
                        help="at most N evenly spaced sentences a voice, each its own (spread_sentences)")  # fmt: skip


def spread_sentences(sentences: list, count: int | None, voice_index: int) -> list:
    """At most `count` of `sentences`, every k-th (k = len // count) from offset voice_index mod k: voices of one
    run speak different sentences (more text for the same cost). All of them when count is None or ≥ len."""
    if count is None or count >= len(sentences):
        return list(sentences)
    if count < 1:
        raise ValueError(f"--max-sentences must be at least 1, got {count}")
    step = len(sentences) // count
    return list(sentences[voice_index % step :: step])[:count]


def grid_train_sentences(grid_dir: Path):
    """Sentences of every other `train` clip of GRID_DIR/split.tsv, by name: (ID grid-CLIP, the words of its .align)."""
    import csv

    from speechface_training.phones.corpora import grid_words
    from speechface_training.phones.festival import Sentence

    with open(grid_dir / "split.tsv", encoding="utf-8", newline="") as handle:
        train = sorted(row["clip"] for row in csv.DictReader(handle, delimiter="\t") if row["split"] == "train")
    return [Sentence(f"grid-{clip}", " ".join(grid_words(grid_dir / "align" / f"{clip}.align"))) for clip in train[::2]]


def _run(args: argparse.Namespace) -> int:
    from speechface_training.phones.engines import synthesize_aligned_corpus
    from speechface_training.phones.festival import SynthesisError, read_sentences, synthesize_corpus
    from speechface_training.phones.sphinx import AlignmentError

    try:
        sentences = grid_train_sentences(args.grid_sentences) if args.grid_sentences else read_sentences(args.sentences)
        for index, voice in enumerate(resolve_festival_voices(args.voices, args.engine)):
            chosen = spread_sentences(sentences, args.max_sentences, index)
            if args.engine == "festival":
                synthesize_corpus(chosen, voice, args.out)
            else:
                synthesize_aligned_corpus(chosen, args.engine, voice, args.out)
    except (SynthesisError, AlignmentError) as error:
        print(f"synthesize: {error}")
        return 2
    count = len(sentences) if args.max_sentences is None else min(args.max_sentences, len(sentences))
    print(f"synthesize: {count} sentences per voice in {args.out}")
    return 0


COMMAND = Command(help=__doc__.strip().splitlines()[0], add_arguments=_add_arguments, run=_run)
