"""Closure and rest table: models and the energy envelope on held-out synthetic voices with exact phone timings.

Speaks the closure sentences with each voice first (cached in --voices-dir, as `synthesize` does), runs each
model through the Python reference runtime, and writes OUT/STEM.md and OUT/STEM.json. Definitions: closure.py.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from speechface_training.cli import Command
from speechface_training.commands.synthesize import DEFAULT_SENTENCES, DEFAULT_VOICES_DIR

SHIPPED_MODELS = Path(__file__).resolve().parents[3] / "public" / "models"


def _add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--model",
        type=Path,
        action="append",
        default=None,
        help="a model's sidecar NAME.json (repeatable; default: the shipped default and paper)",
    )
    parser.add_argument("--voices", nargs="+", default=["held-out"], help="Festival voices, or held-out / train")
    parser.add_argument("--sentences", type=Path, default=DEFAULT_SENTENCES, help="ID<TAB>text file")
    parser.add_argument("--voices-dir", type=Path, default=DEFAULT_VOICES_DIR, help="synthesis cache")
    parser.add_argument("--no-energy", action="store_true", help="leave out the energy envelope row")
    parser.add_argument("--out", type=Path, default=Path("work/closure"), help="report folder")
    parser.add_argument("--stem", default="closure", help="report file names: STEM.md, STEM.json")


def _run(args: argparse.Namespace) -> int:
    from speechface_training.closure import ClosureMetricError
    from speechface_training.closure_eval import (
        EnergyEnvelopeTracks,
        ModelTracks,
        closure_table,
        format_closure_markdown,
        write_closure_report,
    )
    from speechface_training.commands.synthesize import resolve_festival_voices
    from speechface_training.phones.festival import SynthesisError, read_sentences, synthesize_corpus
    from speechface_training.phones.timing import read_phone_tsv
    from speechface_training.runtime import RuntimeInputError

    models = args.model or [SHIPPED_MODELS / "default.json", SHIPPED_MODELS / "paper.json"]
    try:
        predictors = [ModelTracks(path) for path in models]
        if not args.no_energy:
            predictors.append(EnergyEnvelopeTracks())
        sentences = read_sentences(args.sentences)
        voices = {}
        for voice in resolve_festival_voices(args.voices):
            pairs = synthesize_corpus(sentences, voice, args.voices_dir)
            voices[voice] = [(wav, read_phone_tsv(tsv)) for wav, tsv in pairs]
        table = closure_table(predictors, voices)
    except (SynthesisError, RuntimeInputError, ClosureMetricError) as error:
        print(f"closure: {error}")
        return 2
    title = f"Closure and rest on Festival voices {', '.join(voices)} ({len(sentences)} sentences each)"
    path = write_closure_report(table, args.out, stem=args.stem, title=title)
    print(format_closure_markdown(table))
    print(f"closure: wrote {path}")
    return 0


COMMAND = Command(help=__doc__.strip().splitlines()[0], add_arguments=_add_arguments, run=_run)
