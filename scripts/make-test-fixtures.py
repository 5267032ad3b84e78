"""Writes the fixtures of the TypeScript suites that need the Python side, so that they run with Node alone.

Usage (from anywhere): training/.venv/bin/python scripts/make-test-fixtures.py [--out tests/fixtures]
training/tests/test_committed_test_fixtures.py regenerates them into a temporary folder and compares.

  models/tiny-direct.{onnx,json}, -io.json   random-weight (seed 0) model: context windows (B, 6, 4) → 3 FAPs, and
                                             Python onnxruntime's outputs on fixed inputs (B = 5, seed 1)
  models/tiny-pattern.{onnx,json}, -io.json  the same with a sigmoid and 3-bit binary pattern decoding
  models/energy-jaw.{onnx,json}              the browser tests' deterministic model: the `random-default` sidecar
                                             (real default features) with global normalisation (so its preset is
                                             "default-global", not "default", whose normalisation is causal), whose network
                                             opens the jaw (FAP 3) by 400·sigmoid((E + 45 dB) / 4 dB) for the
                                             centre frame's energy E (dBFS), every other FAP 0
  audio/grid-s1-bbaf3s-44k-stereo-24bit.wav  the GRID fixture clip resampled to 44.1 kHz (scipy resample_poly),
                                             ×0.9, on two identical channels, 24-bit PCM
  golden/cli-reference.json                  the Python reference runtime's FAP tracks (`predict_faps`) for the
                                             CLI parity test: each case is a model and an input WAV
"""

import argparse
import json
from pathlib import Path

import numpy as np
import onnxruntime
import soundfile
import torch
from scipy.signal import resample_poly

from speechface_training.golden import shipped_sidecars
from speechface_training.runtime import predict_faps

ROOT = Path(__file__).resolve().parents[1]
GRID_WAV = "tests/fixtures/audio/grid-s1-bbaf3s.wav"
GRID_44K_WAV = "tests/fixtures/audio/grid-s1-bbaf3s-44k-stereo-24bit.wav"
# (model sidecar, input WAV), paths from the repository root: the cases of tests/unit/cli/runCli.test.ts, the
# fixture models and every shipped model (each model sidecar in public/models, found there, on the GRID clip).
CLI_CASES = (
    ("tests/fixtures/models/random-default.json", GRID_WAV),
    ("tests/fixtures/models/random-default.json", GRID_44K_WAV),
    ("tests/fixtures/models/random-paper.json", GRID_WAV),
    *((path.relative_to(ROOT).as_posix(), GRID_WAV) for path in shipped_sidecars(ROOT / "public" / "models")),
)
CLI_GOLDEN_DECIMALS = 6  # FAP units; the parity tolerances are 2e-4 and above

TINY_PAST_FRAMES, TINY_FUTURE_FRAMES, TINY_DIMENSION = 3, 2, 4
TINY_WINDOW = TINY_PAST_FRAMES + 1 + TINY_FUTURE_FRAMES
TINY_FAPS = [3, 4, 5]


def export_onnx(module: torch.nn.Module, example: torch.Tensor, path: Path) -> None:
    torch.onnx.export(
        module,
        (example,),
        str(path),
        input_names=["features"],
        output_names=["output"],
        dynamic_axes={"features": {0: "batch"}, "output": {0: "batch"}},
        opset_version=17,
        dynamo=False,
    )


def write_json(path: Path, value: object) -> None:
    path.write_text(json.dumps(value, indent=1) + "\n")


def write_tiny_model(models: Path, name: str, *, outputs: int, sigmoid: bool, sidecar_extra: dict) -> None:
    layers = [
        torch.nn.Flatten(),
        torch.nn.Linear(TINY_WINDOW * TINY_DIMENSION, 8),
        torch.nn.Tanh(),
        torch.nn.Linear(8, outputs),
    ]
    if sigmoid:
        layers.append(torch.nn.Sigmoid())
    model = torch.nn.Sequential(*layers).eval()
    path = models / f"{name}.onnx"
    export_onnx(model, torch.randn(2, TINY_WINDOW, TINY_DIMENSION), path)
    sidecar = {
        "format": "speechface-model",
        "formatVersion": 1,
        "name": name,
        "preset": "test",
        "modelFile": f"{name}.onnx",
        "features": {"sampleRateHz": 8000, "windowLengthSamples": 160, "hopLengthSamples": 80},
        "featureNames": [f"f{i}" for i in range(TINY_DIMENSION)],
        "featureDimension": TINY_DIMENSION,
        "normalization": {"kind": "global", "mean": [0.0] * TINY_DIMENSION, "std": [1.0] * TINY_DIMENSION},
        "context": {"pastFrames": TINY_PAST_FRAMES, "futureFrames": TINY_FUTURE_FRAMES},
        "lookaheadSeconds": (TINY_FUTURE_FRAMES * 80 + 80) / 8000,
        "input": {"name": "features", "shape": ["batch", TINY_WINDOW, TINY_DIMENSION]},
        "output": {"name": "output", "frameRateHz": 25, "faps": TINY_FAPS, "units": "FAP"},
        "smoothing": {"kind": "none"},
        **sidecar_extra,
    }
    write_json(models / f"{name}.json", sidecar)
    inputs = np.random.default_rng(1).standard_normal((5, TINY_WINDOW, TINY_DIMENSION)).astype(np.float32)  # (B, T, D)
    session = onnxruntime.InferenceSession(str(path), providers=["CPUExecutionProvider"])
    results = session.run(["output"], {"features": inputs})[0]  # (B, outputs)
    write_json(
        models / f"{name}-io.json",
        {"inputs": inputs.reshape(-1).tolist(), "outputs": results.reshape(-1).tolist(), "batch": 5},
    )


def write_tiny_models(models: Path) -> None:
    torch.manual_seed(0)
    write_tiny_model(
        models, "tiny-direct", outputs=len(TINY_FAPS), sigmoid=False, sidecar_extra={"decode": {"kind": "direct"}}
    )
    centroids = np.random.default_rng(2).uniform(-100, 100, (5, len(TINY_FAPS))).round(3).tolist()
    write_tiny_model(
        models,
        "tiny-pattern",
        outputs=3,
        sigmoid=True,
        sidecar_extra={
            "decode": {"kind": "binary_pattern", "bits": 3},
            "patterns": {"faps": TINY_FAPS, "centroids": centroids},
        },
    )


# The energy→jaw sidecar's preset: the default preset's features, with global normalisation.
ENERGY_JAW_PRESET = "default-global"


class EnergyJaw(torch.nn.Module):
    """Undoes the global normalisation of the centre frame's energy and opens the jaw above −45 dBFS."""

    def __init__(self, sidecar: dict) -> None:
        super().__init__()
        self.energy = sidecar["featureNames"].index("energy")
        self.centre = sidecar["context"]["pastFrames"]
        self.faps = len(sidecar["output"]["faps"])
        self.jaw = sidecar["output"]["faps"].index(3)
        self.energy_mean = sidecar["normalization"]["mean"][self.energy]
        self.energy_std = sidecar["normalization"]["std"][self.energy]

    def forward(self, features: torch.Tensor) -> torch.Tensor:  # (B, T, D) → (B, K)
        energy_db = features[:, self.centre, self.energy] * self.energy_std + self.energy_mean  # (B,) dBFS
        opening = 400.0 * torch.sigmoid((energy_db + 45.0) / 4.0)  # (B,) FAP units
        columns = [opening if k == self.jaw else torch.zeros_like(opening) for k in range(self.faps)]
        return torch.stack(columns, dim=1)


def write_energy_jaw_model(models: Path) -> None:
    sidecar = json.loads((ROOT / "tests/fixtures/models/random-default.json").read_text())
    window = sidecar["input"]["shape"][1]
    export_onnx(EnergyJaw(sidecar), torch.zeros(1, window, sidecar["featureDimension"]), models / "energy-jaw.onnx")
    sidecar["normalization"]["kind"] = "global"
    sidecar["features"]["normalization"]["kind"] = "global"
    # Global normalisation (so the network can undo it) is not the default preset's causal one: the sidecar names
    # a preset of its own, so that it claims no preset it contradicts (`preset_mismatches`).
    sidecar["features"]["preset"] = ENERGY_JAW_PRESET
    sidecar.update(
        name="energy-jaw",
        preset=ENERGY_JAW_PRESET,
        modelFile="energy-jaw.onnx",
        training={"data": "none: a fixed test function"},
    )
    sidecar.pop("sequence", None)  # a fixed function of the centre frame: no sequence or streaming model
    sidecar.pop("streaming", None)
    write_json(models / "energy-jaw.json", sidecar)


def write_grid_44k_stereo(path: Path) -> None:
    pcm, rate_hz = soundfile.read(str(ROOT / GRID_WAV), dtype="int16")  # (N,)
    assert rate_hz == 16000, f"{GRID_WAV} is {rate_hz} Hz, expected 16000"
    resampled = resample_poly(pcm.astype(np.float64) / 32768.0, 441, 160)  # (M,) at 44.1 kHz
    mono = np.clip(resampled * 0.9, -1.0, 1.0)
    soundfile.write(str(path), np.stack([mono, mono], axis=1), 44100, subtype="PCM_24")  # (M, 2)


def write_cli_reference(path: Path, audio: Path) -> None:
    """`predict_faps` on each CLI case; the 44.1 kHz input is read from `audio` (the one just written)."""
    cases = []
    for model, wav in CLI_CASES:
        wav_path = audio / Path(wav).name if wav == GRID_44K_WAV else ROOT / wav
        samples, rate_hz = soundfile.read(str(wav_path), dtype="float64", always_2d=True)  # (N, channels)
        # Channels averaged, as the TypeScript WAV reader does.
        track = predict_faps(ROOT / model, samples.mean(axis=1), float(rate_hz))
        cases.append(
            {
                "model": model,
                "input": wav,
                "times": np.round(track.times_s, 9).tolist(),
                "faps": track.fap_ids.tolist(),
                "values": np.round(track.values, CLI_GOLDEN_DECIMALS).tolist(),  # (N, K) FAP units
            }
        )
    path.write_text(json.dumps({"format": "speechface-golden-cli", "formatVersion": 1, "cases": cases}) + "\n")


def write_fixtures(out: Path) -> None:
    for folder in ("models", "audio", "golden"):
        (out / folder).mkdir(parents=True, exist_ok=True)
    write_tiny_models(out / "models")
    write_energy_jaw_model(out / "models")
    write_grid_44k_stereo(out / "audio" / Path(GRID_44K_WAV).name)
    write_cli_reference(out / "golden" / "cli-reference.json", out / "audio")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out", type=Path, default=ROOT / "tests" / "fixtures", help="fixtures folder")
    write_fixtures(parser.parse_args().out)
