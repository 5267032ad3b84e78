"""Exports a tiny random-weight model + sidecar for the runtime's tests, until the training package's fixture
models exist. Usage: python export_tiny_model.py OUT_DIR. Writes tiny-{direct,pattern}.{onnx,json} and, for each,
`-io.json` with fixed inputs and the outputs that Python onnxruntime gives for them."""

import json
import sys
from pathlib import Path

import numpy as np
import onnxruntime
import torch

out = Path(sys.argv[1])
out.mkdir(parents=True, exist_ok=True)
torch.manual_seed(0)
past, future, dim = 3, 2, 4
window = past + 1 + future
faps = [3, 4, 5]


def export(name: str, outputs: int, sigmoid: bool, sidecar_extra: dict) -> None:
    layers = [
        torch.nn.Flatten(),
        torch.nn.Linear(window * dim, 8),
        torch.nn.Tanh(),
        torch.nn.Linear(8, outputs),
    ]
    if sigmoid:
        layers.append(torch.nn.Sigmoid())
    model = torch.nn.Sequential(*layers).eval()
    example = torch.randn(2, window, dim)
    path = out / f"{name}.onnx"
    torch.onnx.export(
        model,
        (example,),
        str(path),
        input_names=["features"],
        output_names=["output"],
        dynamic_axes={"features": {0: "batch"}, "output": {0: "batch"}},
        opset_version=17,
        dynamo=False,
    )
    sidecar = {
        "format": "speechface-model",
        "formatVersion": 1,
        "name": name,
        "preset": "test",
        "modelFile": f"{name}.onnx",
        "features": {
            "sampleRateHz": 8000,
            "windowLengthSamples": 160,
            "hopLengthSamples": 80,
        },
        "featureNames": [f"f{i}" for i in range(dim)],
        "featureDimension": dim,
        "normalization": {"kind": "global", "mean": [0.0] * dim, "std": [1.0] * dim},
        "context": {"pastFrames": past, "futureFrames": future},
        "lookaheadSeconds": (future * 80 + 80) / 8000,
        "input": {"name": "features", "shape": ["batch", window, dim]},
        "output": {"name": "output", "frameRateHz": 25, "faps": faps, "units": "FAP"},
        "smoothing": {"kind": "none"},
        **sidecar_extra,
    }
    (out / f"{name}.json").write_text(json.dumps(sidecar, indent=1))
    rng = np.random.default_rng(1)
    inputs = rng.standard_normal((5, window, dim)).astype(np.float32)  # (B, T, D)
    session = onnxruntime.InferenceSession(
        str(path), providers=["CPUExecutionProvider"]
    )
    outputs_np = session.run(["output"], {"features": inputs})[0]  # (B, outputs)
    io = {
        "inputs": inputs.reshape(-1).tolist(),
        "outputs": outputs_np.reshape(-1).tolist(),
        "batch": 5,
    }
    (out / f"{name}-io.json").write_text(json.dumps(io))


export("tiny-direct", len(faps), False, {"decode": {"kind": "direct"}})
centroids = (
    np.random.default_rng(2).uniform(-100, 100, (5, len(faps))).round(3).tolist()
)
export(
    "tiny-pattern",
    3,
    True,
    {
        "decode": {"kind": "binary_pattern", "bits": 3},
        "patterns": {"faps": faps, "centroids": centroids},
    },
)
