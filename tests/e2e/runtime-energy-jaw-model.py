"""A deterministic test model for the runtime's browser tests: the fixture `random-default` sidecar (real default
features) with global normalisation, and a network that undoes it and opens the jaw (FAP 3) by
400·sigmoid((E + 45 dB) / 4 dB) for the centre frame's energy E in dBFS, every other FAP 0 — the mouth opens when
the frame is louder than −45 dBFS. A runtime that feeds it speech must open the mouth in speech and close it
in silence; what a trained model does is the training package's business.
Usage: python runtime-energy-jaw-model.py OUT_DIR → OUT_DIR/energy-jaw.{json,onnx}."""

import json
import sys
from pathlib import Path

import torch

root = Path(__file__).resolve().parents[2]
out = Path(sys.argv[1])
out.mkdir(parents=True, exist_ok=True)
sidecar = json.loads((root / "tests/fixtures/models/random-default.json").read_text())
energy = sidecar["featureNames"].index("energy")
centre = sidecar["context"]["pastFrames"]
faps = sidecar["output"]["faps"]
jaw = faps.index(3)
energy_mean = sidecar["normalization"]["mean"][energy]
energy_std = sidecar["normalization"]["std"][energy]


class EnergyJaw(torch.nn.Module):
    def forward(self, features: torch.Tensor) -> torch.Tensor:  # (B, T, D) → (B, K)
        energy_db = features[:, centre, energy] * energy_std + energy_mean  # (B,) dBFS
        opening = 400.0 * torch.sigmoid((energy_db + 45.0) / 4.0)  # (B,) FAP units
        columns = [
            opening if k == jaw else torch.zeros_like(opening) for k in range(len(faps))
        ]
        return torch.stack(columns, dim=1)


window = sidecar["input"]["shape"][1]
torch.onnx.export(
    EnergyJaw(),
    (torch.zeros(1, window, sidecar["featureDimension"]),),
    str(out / "energy-jaw.onnx"),
    input_names=["features"],
    output_names=["output"],
    dynamic_axes={"features": {0: "batch"}, "output": {0: "batch"}},
    opset_version=17,
    dynamo=False,
)
sidecar["normalization"]["kind"] = "global"
sidecar["features"]["normalization"]["kind"] = "global"
sidecar.update(
    name="energy-jaw",
    modelFile="energy-jaw.onnx",
    training={"data": "none: a fixed test function"},
)
(out / "energy-jaw.json").write_text(json.dumps(sidecar))
