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
               max_clips: int = 40) -> dict:  # fmt: skip
    """{condition: {model name: eq. (1)}} over the first `max_clips` clips of `split`."""
    from speechface_training.video import iter_prepared

    clips = sorted(iter_prepared(prepared_dir, split=split), key=lambda clip: clip.name)[:max_clips]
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
    return {"split": split, "clips": len(clips), "faps": faps, "errorSquare": table}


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
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    use_cache(args.prediction_cache)
    faps = json.loads(args.evaluation.read_text(encoding="utf-8"))["evalFaps"]
    result = robustness(args.prepared, args.models, faps, max_clips=args.max_clips)
    out = args.out
    Path(out).write_text(json.dumps(result, indent=2) + "\n", encoding="utf-8")
    for condition, scores in result["errorSquare"].items():
        print(f"{condition:50s} " + "  ".join(f"{name} {value:.4f}" for name, value in scores.items()))
