"""Phone alignment with pocketsphinx: GRID s1 from its known words, LibriSpeech by recognition, or a check
against Festival's exact timings.

--grid DIR: DIR/clips/*.mp4 with DIR/align/*.align → OUT/grid-s1/CLIP.tsv. --librispeech DIR: every *.flac
under DIR → OUT/librispeech/UTTERANCE.tsv (confident words only). --festival-check: aligns the Festival voices'
sentences (synthesised as `synthesize` does) from their text and prints the agreement with the exact timings.
Cached and resumable: a clip whose TSV exists is skipped.
"""

from __future__ import annotations

import argparse
import time
from functools import partial
from pathlib import Path

from speechface_training.cli import Command
from speechface_training.commands.synthesize import DEFAULT_SENTENCES, DEFAULT_VOICES_DIR
from speechface_training.engine import add_engine_arguments


def _add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--grid", type=Path, default=None, help="GRID folder with clips/ and align/")
    parser.add_argument("--librispeech", type=Path, default=None, help="folder with LibriSpeech .flac files")
    parser.add_argument("--festival-check", action="store_true", help="measure against Festival's exact timings")
    parser.add_argument("--voices", nargs="+", default=["train", "held-out"], help="Festival voices for the check")
    parser.add_argument("--sentences", type=Path, default=DEFAULT_SENTENCES, help="ID<TAB>text file for the check")
    parser.add_argument("--voices-dir", type=Path, default=DEFAULT_VOICES_DIR, help="synthesis cache")
    parser.add_argument("--out", type=Path, default=Path("work/alignments"), help="alignment cache folder")
    parser.add_argument("--max-clips", type=int, default=None, help="align at most this many clips")
    add_engine_arguments(parser)  # --grid / --librispeech: --engine, --workers, --ray-address
    parser.add_argument("--splits", nargs="+", default=None, metavar="SPLIT",
                        help="--grid: only clips of these splits of DIR/split.tsv (e.g. train val); "
                             "--librispeech: only speakers of these splits of phones/voice_split.py")  # fmt: skip


def grid_clips(grid_dir: Path, splits: list[str] | None) -> list[Path]:
    """GRID_DIR/clips/*.mp4 by name; with `splits`, only the clips that GRID_DIR/split.tsv puts in one of them."""
    import csv

    clips = sorted((grid_dir / "clips").glob("*.mp4"))
    if splits is None:
        return clips
    with open(grid_dir / "split.tsv", encoding="utf-8", newline="") as handle:
        wanted = {row["clip"] for row in csv.DictReader(handle, delimiter="\t") if row["split"] in splits}
    return [clip for clip in clips if clip.stem in wanted]


def librispeech_files(root: Path, splits: list[str] | None) -> list[Path]:
    """ROOT's *.flac by name; with `splits`, only those whose speaker phones/voice_split.py puts in one of them."""
    from speechface_training.phones.voice_split import librispeech_split

    files = sorted(root.rglob("*.flac"), key=lambda path: path.name)
    if splits is None:
        return files
    return [path for path in files if librispeech_split(path.stem.split("-")[0]) in splits]


def _festival_check(args: argparse.Namespace) -> None:
    import numpy as np

    from speechface_training.atomic import write_json_atomic
    from speechface_training.commands.synthesize import resolve_festival_voices
    from speechface_training.phones.agreement import alignment_agreement
    from speechface_training.phones.corpora import festival_alignment_check, festival_recognition_check
    from speechface_training.phones.festival import read_sentences, synthesize_corpus
    from speechface_training.phones.timing import read_phone_tsv

    sentences = read_sentences(args.sentences)
    report = {}
    for voice in resolve_festival_voices(args.voices):
        pairs = synthesize_corpus(sentences, voice, args.voices_dir, progress=False)
        corpus = [(wav, read_phone_tsv(tsv), s.text) for (wav, tsv), s in zip(pairs, sentences, strict=True)]
        exact, aligned, scores, failed = festival_alignment_check(corpus)
        agreement = alignment_agreement(exact, aligned)
        recognition = festival_recognition_check(corpus)
        report[voice] = {
            **agreement.to_json(),
            "score_per_frame_p10": float(np.percentile(scores, 10)),
            "failed_sentences": failed,
            "recognition": {name: kept.__dict__ for name, kept in recognition.items()},
        }
        print(
            f"align: {voice}: median |boundary error| {agreement.median_boundary_error_ms:.1f} ms "
            f"(p90 {agreement.p90_boundary_error_ms:.1f} ms, {agreement.boundaries} boundaries), "
            f"midpoint label match {100 * agreement.midpoint_label_match:.1f} % of {agreement.phones} phones; "
            f"{len(failed)} of {len(corpus)} sentences not aligned"
        )
        for name, kept in recognition.items():
            print(
                f"align: {voice}: recognised, {name}: {kept.kept_phones} phones kept, {100 * kept.precision:.1f} % "
                f"right, {100 * kept.coverage:.1f} % of the exact phones covered"
            )
    write_json_atomic(args.out / "festival-check.json", report)


def _run(args: argparse.Namespace) -> int:
    from speechface_training.engine import EngineError, engine_from_args
    from speechface_training.phones.corpora import align_cached, grid_clip_phones, librispeech_phones
    from speechface_training.phones.festival import SynthesisError
    from speechface_training.phones.sphinx import AlignmentError

    if args.grid is None and args.librispeech is None and not args.festival_check:
        print("align: give --grid DIR, --librispeech DIR or --festival-check")
        return 2
    try:
        engine = engine_from_args(args)
        if args.festival_check:
            _festival_check(args)
        jobs = []
        if args.grid is not None:
            clips = grid_clips(args.grid, args.splits)[: args.max_clips]
            items = [(c.stem, partial(grid_clip_phones, c, args.grid / "align" / f"{c.stem}.align")) for c in clips]
            jobs.append(("grid-s1", items))
        if args.librispeech is not None:
            files = librispeech_files(args.librispeech, args.splits)[: args.max_clips]
            jobs.append(("librispeech", [(f.stem, partial(librispeech_phones, f)) for f in files]))
        for name, items in jobs:
            started = time.monotonic()
            aligned, cached, failures = align_cached(items, args.out / name, desc=f"align {name}", engine=engine)
            elapsed_s = time.monotonic() - started
            print(f"align: {name}: {aligned} aligned in {elapsed_s:.0f} s, {cached} cached, {len(failures)} failed")
            for failure in failures[:10]:
                print(f"  {failure}")
    except (SynthesisError, AlignmentError, EngineError) as error:
        print(f"align: {error}")
        return 2
    return 0


COMMAND = Command(help=__doc__.strip().splitlines()[0], add_arguments=_add_arguments, run=_run)
