"""Train a speaker-independent `live` or `playback` model: FAPs from video, phone classes from every labelled voice.

  nice -n 10 python -m speechface_training phonetic --design trunk --lookahead 0.060 --prepared work/grid-s1 \\
      --alignments work/alignments/grid-s1 --grid-align ../../shared/data/grid-s1/align --voices train \\
      --out work/runs/live-trunk

Designs (models/phonetic.py): `trunk` (shared trunk, FAP and phone heads) and `posterior` (FAPs from phone
posteriors only). Loss and data: phonetic_train.py. The run folder exports with `export --run` like a `default` run.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from speechface_training.cli import Command
from speechface_training.commands.synthesize import DEFAULT_VOICES_DIR
from speechface_training.commands.train import add_run_arguments, run_config_arguments


def _integers(text: str) -> tuple[int, ...]:
    """'1,2,4' → (1, 2, 4) (--dilations, --phone-offsets)."""
    return tuple(int(part) for part in text.split(","))


def _floats(text: str) -> tuple[float, ...]:
    """'1.25,0.85' → (1.25, 0.85) (--voice-speeds)."""
    return tuple(float(part) for part in text.split(","))


def voice_folder_split(folder: str) -> str:
    """The split (phones/voice_split.py) of a `synthesize` voice folder: ENGINE-VOICE for flite and espeak-ng,
    the bare voice name for Festival. Raises KeyError for a voice the split does not name."""
    from speechface_training.phones.voice_split import split_of

    for engine in ("flite", "espeak-ng"):
        if folder.startswith(f"{engine}-"):
            return split_of(engine, folder[len(engine) + 1 :])
    return split_of("festival", folder)


def _add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--design", choices=["trunk", "posterior"], required=True, help="models/phonetic.py")
    add_run_arguments(parser, epochs=12, augmented_copies=1, time_budget_s=1500.0)  # --prepared: GRID s1
    parser.add_argument("--lookahead", type=float, default=0.060, help="look-ahead budget, s (live 0.060, ≤ 0.250)")
    parser.add_argument("--dilations", type=_integers, default=(1, 2, 4), help="e.g. 1,2,4 (window 30 frames)")
    parser.add_argument("--channels", type=int, default=64, help="convolution width")
    parser.add_argument("--phone-offsets", type=_integers, default=None,
                        help="phone-head times around the output frame, 10 ms frames (default: trunk 0, "
                             "posterior -8,0,4,8 within the look-ahead)")  # fmt: skip
    parser.add_argument("--alignments", type=Path, default=None, help="CLIP.tsv phone alignments (`align --grid`)")
    parser.add_argument("--grid-align", type=Path, default=None, help="GRID's align/ folder: silences of every clip")
    parser.add_argument("--voices", nargs="+", default=["train"],
                        help="voice folders of --voices-dir (kal_diphone, flite-awb, espeak-ng-en-us, ...) or "
                             "train (Festival's train voices); each a train voice of voice_split.py")  # fmt: skip
    parser.add_argument("--voices-dir", type=Path, default=DEFAULT_VOICES_DIR, help="`synthesize` output folder")
    parser.add_argument("--librispeech", type=Path, default=None, help="LibriSpeech folder (.flac) of the alignments")
    parser.add_argument("--librispeech-alignments", type=Path, default=None,
                        help="`align --librispeech DIR --splits train` TSVs: train speakers only")  # fmt: skip
    parser.add_argument("--patience", type=int, default=4, help="epochs without a better s1 validation loss")
    parser.add_argument("--voice-augmented-copies", type=int, default=2, help="perturbed copies per utterance")
    parser.add_argument("--voice-speeds", type=_floats, default=None,
                        help="speed factor of each perturbed voice copy, e.g. 1.25,0.85 (> 1: a shorter vocal "
                             "tract, higher pitch); default: the seeded draws (1.08, 0.85)")  # fmt: skip
    parser.add_argument("--max-voice-utterances", type=int, help="only the first N utterances of each voice")
    parser.add_argument("--closure-weight", type=float, default=3.0, help="extra FAP weight inside /p b m/")
    parser.add_argument("--phone-weight", type=float, default=0.3, help="weight of the phone cross entropy")
    parser.add_argument("--template-weight", type=float, default=0.0,
                        help="weight of the pull of voices without video to s1's mean face of each phone class "
                             "(phonetic_train.py; 0: off, as in rounds 1-3)")  # fmt: skip


def _run(args: argparse.Namespace) -> int:
    import json

    from speechface_training.commands.synthesize import resolve_festival_voices
    from speechface_training.dataset import DatasetError
    from speechface_training.phonetic_train import PhoneticTrainConfig, train_phonetic

    voices = resolve_festival_voices(args.voices)
    for voice in voices:
        try:
            split = voice_folder_split(voice)
        except KeyError as error:
            print(f"phonetic: {error.args[0]}")
            return 2
        if split != "train":
            print(f"phonetic: {voice} is a {split} voice (phones/voice_split.py): train only on train voices")
            return 2
    recorded = {}
    if (args.librispeech is None) != (args.librispeech_alignments is None):
        print("phonetic: give --librispeech and --librispeech-alignments together")
        return 2
    if args.librispeech is not None:
        from speechface_training.phones.corpora import librispeech_train_corpus

        try:
            recorded["librispeech"] = librispeech_train_corpus(args.librispeech, args.librispeech_alignments)
        except ValueError as error:
            print(f"phonetic: {error}")
            return 2
    offsets = args.phone_offsets or ((0,) if args.design == "trunk" else (-8, 0, 4, 8))
    config = PhoneticTrainConfig(
        architecture=args.design,
        lookahead_budget_s=args.lookahead,
        dilations=args.dilations,
        channels=args.channels,
        phone_offsets_frames=offsets,
        epochs=args.epochs,
        patience_epochs=args.patience,
        voice_augmented_copies=args.voice_augmented_copies,
        voice_speed_factors=args.voice_speeds,
        phone_weight=args.phone_weight,
        closure_weight=args.closure_weight,
        template_weight=args.template_weight,
        max_voice_utterances=args.max_voice_utterances,
        **run_config_arguments(args),
    )
    try:
        run = train_phonetic(config, args.prepared, args.out, alignments_dir=args.alignments,
                             grid_align_dir=args.grid_align, voices_dir=args.voices_dir,
                             voices=voices, cache_dir=args.cache, recorded=recorded)  # fmt: skip
    except DatasetError as error:
        print(f"phonetic: {error}")
        return 2
    print(json.dumps({"metrics": run["metrics"], "seconds": run["seconds"], "data": run["data"]}, indent=2))
    print(f"wrote {args.out}/checkpoint.pt, run.json, loss.png")
    return 0


COMMAND = Command(help=__doc__.strip().splitlines()[0], add_arguments=_add_arguments, run=_run)
