"""Score models and baselines on a folder of videos: the paper's Table 2, per-FAP RMSE, lip r, offset, Fig. 6.

Prepares the videos first (into OUT/prepared) unless --prepared names a folder `prepare` wrote. Writes
OUT/evaluation.md, OUT/evaluation.json and OUT/fig6.png. Definitions: `speechface_training/evaluate.py`.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from speechface_training.cli import Command


def _add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--model", type=Path, action="append", default=[], help="a model's sidecar NAME.json (repeatable)"
    )
    parser.add_argument("--videos", type=Path, default=None, help="the folder of videos (prepared unless --prepared)")
    parser.add_argument("--prepared", type=Path, default=None, help="a folder `prepare` wrote for these videos")
    parser.add_argument("--out", required=True, type=Path, help="folder for the report")
    parser.add_argument("--faps", type=int, nargs="+", default=None, help="FAPs of Table 2 (default: shared FAPs)")
    parser.add_argument("--patterns", type=Path, default=None, help="pattern book for pattern accuracy")
    parser.add_argument("--splits", nargs="+", default=["train", "test"], help="splits to score (default: train test)")
    parser.add_argument("--max-clips", type=int, default=None, help="score at most this many clips per split")
    parser.add_argument("--workers", type=int, default=1, help="prepare workers, when preparing")
    parser.add_argument(
        "--split-file", type=Path, default=None, help="when preparing: a TSV of clip and split (default: split.tsv)"
    )
    parser.add_argument("--name", default=None, help="data name in the report title")
    parser.add_argument("--stem", default="evaluation", help="report file names: STEM.md, STEM.json")
    parser.add_argument("--closure-voices", nargs="+", default=None,
                        help="also the closure/rest table (closure_eval.py) of the models and the energy envelope on "
                             "these Festival voices, e.g. held-out (spoken and cached in --voices-dir)")  # fmt: skip
    parser.add_argument("--voices-dir", type=Path, default=Path("work/voices"), help="synthesis cache for the above")
    parser.add_argument("--prediction-cache", type=Path, default=None,
                        help="cache the models' predictions here (prediction_cache.py): a model that did not change "
                             "is not run again")  # fmt: skip
    parser.add_argument("--unseen", action="store_true",
                        help="also the issue-9 table on the unseen set (unseen.py): every held-out synthetic voice "
                             "speaking the same 32 sentences; --librispeech adds test-split speakers")  # fmt: skip
    parser.add_argument("--unseen-voices-dir", type=Path, default=Path("work/eval-voices"),
                        help="synthesis cache of the held-out voices for --unseen")  # fmt: skip
    parser.add_argument("--librispeech", type=Path, default=None,
                        help="with --unseen: the LibriSpeech folder whose test-split speakers are scored")  # fmt: skip
    parser.add_argument("--librispeech-alignments", type=Path, default=Path("work/alignments/librispeech-heldout"),
                        help="their alignment cache (resumable; one TSV per utterance)")  # fmt: skip


def _run(args: argparse.Namespace) -> int:
    from speechface_training.cluster import ClusterError, read_pattern_book
    from speechface_training.evaluate import (
        ClipData,
        EvaluationError,
        ModelPredictor,
        PatternOracle,
        evaluate_predictor,
        evaluation_faps,
        fit_baselines,
    )
    from speechface_training.evaluate_report import plot_fig6, write_report
    from speechface_training.prediction_cache import use_cache
    from speechface_training.runtime import RuntimeInputError
    from speechface_training.summary_figures import write_evaluation_summary
    from speechface_training.video import PreparedDatasetError, iter_prepared, read_manifest

    use_cache(args.prediction_cache)
    try:
        if args.prepared is None:
            if args.videos is None:
                raise EvaluationError("give --videos DIR (to prepare) or --prepared DIR")
            from speechface_training.prepare import prepare_folder

            args.prepared = args.out / "prepared"
            prepare_folder(args.videos, args.prepared, workers=args.workers, split_file=args.split_file)
        manifest = read_manifest(args.prepared)
        models = [ModelPredictor(path) for path in args.model]
        truth_faps = [int(fap) for fap in manifest["fap_ids"]]
        eval_faps = evaluation_faps(models, truth_faps, args.faps)

        clips = []
        taken: dict[str, int] = {}
        has_splits = any(entry.get("split") for entry in manifest["clips"])
        for clip in iter_prepared(args.prepared):
            split = clip.split if has_splits else "all"
            if has_splits and split not in args.splits and split != "train":
                continue
            samples, sample_rate_hz = clip.load_audio()
            if samples.ndim != 1:
                samples = samples.mean(axis=1)
            clips.append(
                ClipData(
                    name=clip.name,
                    split=split,
                    frame_times_s=clip.frame_times_s,
                    fap_ids=tuple(int(f) for f in clip.fap_ids),
                    faps=clip.faps,
                    valid=clip.valid,
                    samples=samples,
                    sample_rate_hz=float(sample_rate_hz),
                )
            )
        train = [clip for clip in clips if clip.split in ("train", "all")]
        if not has_splits:
            print("evaluate: the videos have no split; the baselines are fitted on the scored clips themselves")
        rate = models[0].frame_rate_hz if models else float(manifest["clips"][0]["fps"])
        baselines = fit_baselines(train, truth_faps, frame_rate_hz=rate)
        scored = []
        for split in args.splits if has_splits else ["all"]:
            in_split = sorted((clip for clip in clips if clip.split == split), key=lambda clip: clip.name)
            scored += in_split[: args.max_clips] if args.max_clips else in_split
            taken[split] = min(len(in_split), args.max_clips or len(in_split))
        if not scored:
            raise EvaluationError(f"no prepared clip is in the splits {args.splits}")

        pattern_book, pattern_source = None, "none (no --patterns and no model with patterns)"
        if args.patterns is not None:
            pattern_book, pattern_source = read_pattern_book(args.patterns), f"`{args.patterns}`"
        else:
            for model in models:
                if model.pattern_book is not None:
                    pattern_book, pattern_source = model.pattern_book, f"the patterns of `{model.sidecar_path}`"
                    break
        if pattern_book is not None and not all(fap in truth_faps for fap in pattern_book["faps"]):
            pattern_book, pattern_source = None, "none (the pattern book's FAPs are not all tracked)"

        references = []
        if pattern_book is not None and all(fap in pattern_book["faps"] for fap in eval_faps):
            references.append(PatternOracle(pattern_book, rate))
        predictors = [*baselines, *references, *models]
        results = []
        for predictor in predictors:
            print(f"evaluate: {predictor.name} on {len(scored)} clips")
            results.append(evaluate_predictor(predictor, scored, eval_faps=eval_faps, pattern_book=pattern_book))
    except (EvaluationError, PreparedDatasetError, RuntimeInputError, ClusterError) as error:
        print(f"evaluate: {error}")
        return 2

    closure = _closure_table(args) if args.closure_voices else None
    if closure is not None and not isinstance(closure, dict):
        return closure
    unseen = _unseen_table(args, results) if args.unseen else None
    if unseen is not None and not isinstance(unseen, dict):
        return unseen
    data = {
        "name": args.name or args.prepared.name,
        "prepared": str(args.prepared),
        "clips": len(scored),
        "clips_by_split": taken,
        "models": [str(path) for path in args.model],
    }
    if closure is not None:
        data["closure"] = closure  # {predictor: {voice: row}}, closure_eval.score_voice's rows
    if unseen is not None:
        data["unseen"] = unseen  # description, voices, pools, closure {predictor: {voice: row}}, issue9 rows
    paths = write_report(
        args.out, results, data=data, eval_faps=eval_faps, pattern_source=pattern_source, stem=args.stem
    )
    paths.append(write_evaluation_summary(paths[1], args.out / f"{args.stem}-summary.png"))  # summary_figures.py
    if closure is not None:
        from speechface_training.closure_eval import format_closure_markdown

        with open(paths[0], "a", encoding="utf-8") as markdown:
            voices = ", ".join(next(iter(closure.values())))
            markdown.write(f"\n## Closure and rest on Festival voices {voices} (closure.py)\n\n")
            markdown.write(format_closure_markdown(closure))
    if unseen is not None:
        from speechface_training.evaluate_report import unseen_markdown

        with open(paths[0], "a", encoding="utf-8") as markdown:
            markdown.write(unseen_markdown(unseen))
    if plot_fig6(args.out / "fig6.png", scored, [*baselines[1:], *models]):
        paths.append(args.out / "fig6.png")
    for result in results:
        errors = ", ".join(f"{split} {metrics['error_square']:.4f}" for split, metrics in result["splits"].items())
        print(f"  {result['name']:<12} eq. (1): {errors}")
    print("evaluate: wrote " + ", ".join(str(path) for path in paths))
    return 0


def _closure_table(args: argparse.Namespace) -> dict | int:
    """The closure/rest table of every --model and the energy envelope on --closure-voices, or exit status 2."""
    from speechface_training.closure import ClosureMetricError
    from speechface_training.closure_eval import EnergyEnvelopeTracks, ModelTracks, closure_table
    from speechface_training.commands.synthesize import DEFAULT_SENTENCES, resolve_festival_voices
    from speechface_training.phones.festival import SynthesisError, read_sentences, synthesize_corpus
    from speechface_training.phones.timing import read_phone_tsv

    try:
        sentences = read_sentences(DEFAULT_SENTENCES)
        voices = {}
        for voice in resolve_festival_voices(args.closure_voices):
            pairs = synthesize_corpus(sentences, voice, args.voices_dir)
            voices[voice] = [(wav, read_phone_tsv(tsv)) for wav, tsv in pairs]
        predictors = [*(ModelTracks(path) for path in args.model), EnergyEnvelopeTracks()]
        return closure_table(predictors, voices)
    except (SynthesisError, ClosureMetricError) as error:
        print(f"evaluate: {error}")
        return 2


def _unseen_table(args: argparse.Namespace, results: list[dict]) -> dict | int:
    """The closure/rest table on the unseen set and the issue-9 rows (evaluate_report.issue9_rows), or status 2."""
    from speechface_training.closure import ClosureMetricError
    from speechface_training.closure_eval import EnergyEnvelopeTracks, ModelTracks, closure_table
    from speechface_training.evaluate_report import issue9_rows
    from speechface_training.phones.festival import SynthesisError
    from speechface_training.phones.sphinx import AlignmentError
    from speechface_training.unseen import UnseenSetError, unseen_set

    try:
        unseen = unseen_set(args.unseen_voices_dir, args.librispeech, args.librispeech_alignments)
        predictors = [*(ModelTracks(path) for path in args.model), EnergyEnvelopeTracks()]
        pools = unseen.pools()
        closure = closure_table(predictors, unseen.voices(), pools=pools)
    except (SynthesisError, AlignmentError, ClosureMetricError, UnseenSetError) as error:
        print(f"evaluate: {error}")
        return 2
    voices = list(unseen.synthetic)
    return {
        "description": unseen.description,
        "voices": voices,
        "pools": {pool: members for pool, members in pools.items()},
        "librispeech_failures": unseen.librispeech_failures,
        "closure": closure,
        "issue9": issue9_rows(results, closure, synthetic_voices=voices, pools=pools),
    }


COMMAND = Command(help=__doc__.strip().splitlines()[0], add_arguments=_add_arguments, run=_run)
