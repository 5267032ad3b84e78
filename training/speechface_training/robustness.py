"""How the models hold up when the audio is unlike the studio's: equation (1) on prepared clips whose audio is
perturbed (noise, telephone band, reverberation, gain, a higher or lower voice by resampling), for model cards.

The perturbations are `dataset.Augmentation`s with fixed parameters (seeds fixed): the default model was trained on
random draws of the same kinds, the paper model on clean audio only. Speed/pitch changes also change the timing, so
the tracked face is read at t·speed for a prediction at t. Scored on valid frames over `faps`, pooled over clips.

    python -c "from speechface_training.robustness import main; main()" PREPARED EVALUATION_JSON OUT_JSON MODEL... \
        [--max-clips N] [--prediction-cache DIR]

Every model is scored on the same clips (the first N of `split` by name, 40 by default). With --prediction-cache,
a model that did not change is not run again (prediction_cache.py).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

from speechface_training.dataset import Augmentation, interpolate_track
from speechface_training.metrics import error_square
from speechface_training.prediction_cache import predict

CONDITIONS: dict[str, Augmentation] = {
    "clean": Augmentation(),
    "white noise, 10 dB SNR": Augmentation(noise_snr_db=10.0, seed=1),
    "telephone band, 300-3400 Hz": Augmentation(band_hz=(300.0, 3400.0)),
    "reverberation, RT60 0.6 s": Augmentation(reverb_rt60_s=0.6, seed=2),
    "gain -20 dB": Augmentation(gain_db=-20.0),
    "voice x1.2 (higher pitch and formants, faster)": Augmentation(speed_factor=1.2),
    "voice x0.85 (lower pitch and formants, slower)": Augmentation(speed_factor=0.85),
}


def robustness(prepared_dir: Path, sidecars: list[Path], faps: list[int], *, split: str = "test",
               max_clips: int = 40, clip_names: list[str] | None = None) -> dict:  # fmt: skip
    """{condition: {model name: eq. (1)}} over the first `max_clips` clips of `split` by name, or over the clips
    named in `clip_names` (so that runs on a prepared folder that grows score the same clips)."""
    from speechface_training.video import iter_prepared

    clips = sorted(iter_prepared(prepared_dir, split=split), key=lambda clip: clip.name)
    if clip_names is not None:
        missing = sorted(set(clip_names) - {clip.name for clip in clips})
        if missing:
            raise ValueError(f"clips {missing[:5]} are not prepared in the {split!r} split of {prepared_dir}")
        clips = [clip for clip in clips if clip.name in set(clip_names)]
    clips = clips[:max_clips]
    table: dict[str, dict[str, float]] = {}
    for condition, augmentation in CONDITIONS.items():
        table[condition] = {}
        for sidecar in sidecars:
            truths, predictions = [], []
            for clip in clips:
                samples, rate = clip.load_audio()
                perturbed, read_rate = augmentation.apply(samples, rate)
                times_s, fap_ids, values = predict(sidecar, perturbed, read_rate)
                columns = [list(clip.fap_ids).index(f) for f in faps]
                truth, ok = interpolate_track(
                    clip.frame_times_s, clip.faps[:, columns], clip.valid, times_s * (read_rate / rate)
                )
                predicted = values[:, [list(fap_ids).index(f) for f in faps]]
                truths.append(truth[ok])
                predictions.append(predicted[ok])
            table[condition][Path(sidecar).stem] = error_square(np.concatenate(truths), np.concatenate(predictions))
    names = [clip.name for clip in clips]
    return {"split": split, "clips": len(clips), "clipNames": names, "faps": faps, "errorSquare": table}


def robustness_markdown(result: dict) -> str:
    """The table of `robustness`'s result: one row per condition, one column per model, and each model's ratio
    to its own clean figure (1.00 = unaffected)."""
    names = list(next(iter(result["errorSquare"].values())))
    clean = result["errorSquare"].get("clean", {})
    lines = [
        f"Equation (1) on {result['clips']} `{result['split']}` clips with perturbed audio, FAPs {result['faps']} "
        "(lower is better; in brackets: × the model's clean figure).",
        "",
        "| condition | " + " | ".join(names) + " |",
        "| --- | " + " | ".join("---" for _ in names) + " |",
    ]
    for condition, scores in result["errorSquare"].items():
        cells = []
        for name in names:
            ratio = f" ({scores[name] / clean[name]:.2f}×)" if clean.get(name) and condition != "clean" else ""
            cells.append(f"{scores[name]:.4f}{ratio}")
        lines.append(f"| {condition} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> None:
    import argparse

    from speechface_training.prediction_cache import use_cache

    parser = argparse.ArgumentParser(prog="robustness", description=__doc__.strip().splitlines()[0])
    parser.add_argument("prepared", type=Path)
    parser.add_argument("evaluation", type=Path, help="an evaluation.json: its evalFaps are scored")
    parser.add_argument("out", type=Path)
    parser.add_argument("models", type=Path, nargs="+", help="sidecars NAME.json")
    parser.add_argument("--max-clips", type=int, default=40, help="the first N test clips by name")
    parser.add_argument("--prediction-cache", type=Path, default=None, help="prediction_cache.py folder")
    parser.add_argument("--clips", type=Path, default=None, help="a file of clip names, one a line: score these")
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    use_cache(args.prediction_cache)
    faps = json.loads(args.evaluation.read_text(encoding="utf-8"))["evalFaps"]
    names = args.clips.read_text(encoding="utf-8").split() if args.clips else None
    result = robustness(args.prepared, args.models, faps, max_clips=args.max_clips, clip_names=names)
    if names is None:
        args.out.with_suffix(".clips.txt").write_text("\n".join(result["clipNames"]) + "\n", encoding="utf-8")
    out = args.out
    Path(out).write_text(json.dumps(result, indent=2) + "\n", encoding="utf-8")
    Path(out).with_suffix(".md").write_text(robustness_markdown(result), encoding="utf-8")
    for condition, scores in result["errorSquare"].items():
        print(f"{condition:50s} " + "  ".join(f"{name} {value:.4f}" for name, value in scores.items()))
