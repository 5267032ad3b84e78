"""The sequence model: a convolutional network exported a second time, over a whole run of feature frames.

The batch model (`NAME.onnx`, docs/contract.md) maps one context window (B, T, D) to one output frame, so a stream
that calls it once per output frame recomputes the whole receptive field although consecutive windows share all but
`framesPerOutput` frames. The `default` network is a stack of unpadded convolutions whose receptive field is the
window: run over a longer run of frames (B, L, D), position j of its trunk is exactly the window starting at frame
`input_stride·j`. `NAME.sequence.onnx` is that: input `features` (B, L, D) with L = T + framesPerOutput·(P − 1), output
`output` (B, P, K), output p being the batch model on frames [p·framesPerOutput, p·framesPerOutput + T). Each layer is
computed once per new input; the runtime feeds it the contiguous frames of a block of windows (docs/contract.md,
"Sequence model").

`export_model` (export.py) writes it beside every model whose network allows it; `add_sequence_model` adds it to a
model already exported (the shipped ones), rebuilding the network from the batch ONNX's own weights, so the weights
stay those of `NAME.onnx`. Either way the sequence model is checked against the batch ONNX before the sidecar names it.

    python -m speechface_training.sequence_export public/models/default.json   # adds default.sequence.onnx
"""

from __future__ import annotations

import argparse
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import torch
from torch import nn

from speechface_training.atomic import write_text_atomic
from speechface_training.models import DefaultNet, DefaultNetConfig
from speechface_training.sidecar import check_sidecar, read_sidecar, sidecar_json_text

INPUT_NAME = "features"
OUTPUT_NAME = "output"
SEQUENCE_SUFFIX = ".sequence.onnx"
# sequence ONNX vs batch ONNX on the same windows: |sequence − batch| ≤ 3e-5 · (1 + rms_k), rms_k output k's RMS.
# onnxruntime sums a long convolution in another order than a 30-frame one: on the golden vectors of the fixture
# model (outputs of ~100 FAP units) the two differ by up to 1.04e-5 · (1 + rms_k), float32 rounding, 7e-5 FAP units.
SEQUENCE_TOLERANCE = 3e-5
CHECK_OUTPUT_FRAMES = 48  # output frames in the check's random sequence


class SequenceExportError(RuntimeError):
    """The sequence model could not be written or does not equal the batch model; the message says why."""


def has_sequence_form(model: nn.Module) -> bool:
    """Whether `model` is a convolution over time whose trunk position j is the window at frame stride·j: DefaultNet
    (`trunk` + `head`) or a network built the same way with a `heads` method (issue 9's models/phonetic.py)."""
    config = getattr(model, "config", None)
    return (
        callable(getattr(model, "trunk", None))
        and (isinstance(model, DefaultNet) or callable(getattr(model, "heads", None)))
        and isinstance(getattr(config, "input_stride", None), int)
        and hasattr(model, "output_std")
        and hasattr(model, "output_mean")
    )


class SequenceNet(nn.Module):
    """A network over a run of frames: (B, L, D) → (B, P, K), output p = the window at frame p·frames_per_output."""

    def __init__(self, net: nn.Module, frames_per_output: int) -> None:
        super().__init__()
        self.net = net
        self.step = frames_per_output // net.config.input_stride  # trunk positions per output frame

    def forward(self, features: torch.Tensor) -> torch.Tensor:
        hidden = self.net.trunk(features.transpose(1, 2))[:, :, :: self.step].transpose(1, 2)  # (B, P, C)
        flat = hidden.reshape(-1, hidden.shape[2])  # (B·P, C): the heads read one hidden state per window
        standardised = self.net.heads(flat)[0] if hasattr(self.net, "heads") else self.net.head(flat)  # (B·P, K)
        outputs = standardised * self.net.output_std + self.net.output_mean  # (B·P, K) FAP units
        return outputs.reshape(hidden.shape[0], hidden.shape[1], -1)  # (B, P, K)


def frames_per_output(features: dict[str, Any], output_frame_rate_hz: float) -> int | None:
    """Feature frames between consecutive output frames' windows, when it is a whole number; else None."""
    ratio = float(features["sampleRateHz"]) / (int(features["hopLengthSamples"]) * float(output_frame_rate_hz))
    whole = round(ratio)
    return whole if whole >= 1 and abs(ratio - whole) < 1e-9 else None


def sequence_frames_per_output(model: nn.Module, features: dict[str, Any], output_frame_rate_hz: float) -> int | None:
    """framesPerOutput of the sequence model `model` allows, or None when it has none (not a convolution over time,
    or windows that do not start on its stride)."""
    if not has_sequence_form(model):
        return None
    step = frames_per_output(features, output_frame_rate_hz)
    if step is None or step % model.config.input_stride != 0:
        return None
    return step


def sequence_path(onnx_path: Path) -> Path:
    """NAME.onnx → NAME.sequence.onnx beside it."""
    return onnx_path.with_name(onnx_path.name.removesuffix(".onnx") + SEQUENCE_SUFFIX)


def export_sequence_onnx(model: nn.Module, *, frames_per_output: int, path: Path) -> None:
    """Write the sequence model of `model`: `features` (batch, frames, D) → `output` (batch, outputs, K)."""
    from speechface_training.export import write_onnx

    sequence = SequenceNet(model.eval(), frames_per_output)
    example = torch.zeros(1, model.config.window_frames + frames_per_output, model.config.feature_dimension)
    axes = {INPUT_NAME: {0: "batch", 1: "frames"}, OUTPUT_NAME: {0: "batch", 1: "outputs"}}
    write_onnx(sequence, example, path, dynamic_axes=axes)


def sequence_from_windows(windows: np.ndarray, frames_per_output: int) -> np.ndarray:
    """Consecutive windows (N, T, D) that overlap by T − frames_per_output frames → their frames (T + k·(N − 1), D)."""
    rest = windows[1:, windows.shape[1] - frames_per_output :].reshape(-1, windows.shape[2])
    return np.concatenate([windows[0], rest])


def windows_of_sequence(sequence: np.ndarray, window_frames: int, frames_per_output: int) -> np.ndarray:
    """(L, D) frames → the windows (P, T, D) the sequence model's outputs stand for."""
    count = (sequence.shape[0] - window_frames) // frames_per_output + 1
    return np.stack([sequence[p * frames_per_output : p * frames_per_output + window_frames] for p in range(count)])


def max_scaled_difference(actual: np.ndarray, expected: np.ndarray) -> float:
    """The contract's measure of two runs of one network, (N, K) each: largest |actual − expected| / (1 + rms_k),
    rms_k output k's RMS over `expected`."""
    scale = 1.0 + np.sqrt(np.mean(expected.astype(np.float64) ** 2, axis=0, keepdims=True))  # (1, K)
    return float(np.max(np.abs(actual - expected) / scale))


def random_check_run(
    batch_onnx: Path, *, window_frames: int, feature_dimension: int, frames_per_output: int, seed: int
) -> tuple[np.ndarray, np.ndarray]:
    """A seeded random run of CHECK_OUTPUT_FRAMES windows' frames (L, D) and the batch model's outputs on its
    windows (P, K), through onnxruntime: what another network of the same weights must reproduce."""
    import onnxruntime

    frames = window_frames + frames_per_output * (CHECK_OUTPUT_FRAMES - 1)
    sequence = np.random.default_rng(seed).standard_normal((frames, feature_dimension)).astype(np.float32)  # (L, D)
    windows = windows_of_sequence(sequence, window_frames, frames_per_output)  # (P, T, D)
    batch = onnxruntime.InferenceSession(str(batch_onnx), providers=["CPUExecutionProvider"])
    (expected,) = batch.run([OUTPUT_NAME], {INPUT_NAME: windows})  # (P, K)
    return sequence, expected


def max_sequence_batch_difference(
    batch_onnx: Path, sequence_onnx: Path, *, window_frames: int, feature_dimension: int, frames_per_output: int
) -> float:
    """Largest |sequence − batch| / (1 + rms_k) over a seeded random run of frames, both through onnxruntime."""
    import onnxruntime

    sequence, expected = random_check_run(
        batch_onnx,
        window_frames=window_frames,
        feature_dimension=feature_dimension,
        frames_per_output=frames_per_output,
        seed=4321,
    )
    streamed = onnxruntime.InferenceSession(str(sequence_onnx), providers=["CPUExecutionProvider"])
    (actual,) = streamed.run([OUTPUT_NAME], {INPUT_NAME: sequence[None]})  # (1, P, K)
    if actual.shape != (1, *expected.shape):
        raise SequenceExportError(f"the sequence model gave {actual.shape}, expected {(1, *expected.shape)}")
    return max_scaled_difference(actual[0], expected)


def write_sequence_model(
    model: nn.Module, sidecar: dict[str, Any], *, onnx_path: Path, feature_dimension: int
) -> dict[str, Any] | None:
    """Write NAME.sequence.onnx beside the batch model `onnx_path` and return the sidecar's `sequence` entry, or
    None (and write nothing) when the network has no sequence form. Raises SequenceExportError if it ≠ the batch."""
    step = sequence_frames_per_output(model, sidecar["features"], sidecar["output"]["frameRateHz"])
    if step is None:
        return None
    path = sequence_path(onnx_path)
    export_sequence_onnx(model, frames_per_output=step, path=path)
    window_frames = int(sidecar["input"]["shape"][1])
    difference = max_sequence_batch_difference(
        onnx_path, path, window_frames=window_frames, feature_dimension=feature_dimension, frames_per_output=step
    )
    if not difference <= SEQUENCE_TOLERANCE:
        path.unlink(missing_ok=True)
        raise SequenceExportError(
            f"the sequence model differs from the batch model by {difference:.3g} (> {SEQUENCE_TOLERANCE}): not written"
        )
    return {"modelFile": path.name, "framesPerOutput": step}


def default_net_from_onnx(onnx_path: Path, sidecar: dict[str, Any]) -> DefaultNet:
    """The DefaultNet whose weights are those of the exported batch model `onnx_path` (batch norm folded into the
    convolutions by the exporter, so the rebuilt blocks have none)."""
    import onnx
    from onnx import numpy_helper

    graph = onnx.load(str(onnx_path)).graph
    weights = {item.name: torch.from_numpy(numpy_helper.to_array(item).copy()) for item in graph.initializer}
    convs = [node for node in graph.node if node.op_type == "Conv"]
    if "input.weight" not in weights or len(convs) < 2:
        raise SequenceExportError(f"{onnx_path} is not an exported DefaultNet (no input convolution)")
    dilations = []
    for node in convs[1:]:
        attributes = {attribute.name: attribute for attribute in node.attribute}
        dilations.append(int(attributes["dilations"].ints[0]) if "dilations" in attributes else 1)
    input_weight = weights["input.weight"]  # (C, D, stride)
    config = DefaultNetConfig(
        past_frames=int(sidecar["context"]["pastFrames"]),
        future_frames=int(sidecar["context"]["futureFrames"]),
        feature_dimension=int(input_weight.shape[1]),
        output_dimension=int(weights["head.2.bias"].shape[0]),
        channels=int(input_weight.shape[0]),
        input_stride=int(input_weight.shape[2]),
        dilations=tuple(dilations),
    )
    net = DefaultNet(config)
    with torch.no_grad():
        net.input.weight.copy_(input_weight)
        net.input.bias.copy_(weights["input.bias"])
        for block, node in zip(net.blocks, convs[1:], strict=True):
            block.conv.weight.copy_(weights[node.input[1]])
            block.conv.bias.copy_(weights[node.input[2]])
            block.norm = nn.Identity()  # folded into the convolution above
        for name in ("head.0.weight", "head.0.bias", "head.2.weight", "head.2.bias"):
            net.get_parameter(name).copy_(weights[name])
        net.set_output_statistics(weights["output_mean"], weights["output_std"])
    return net.eval()


def add_network(
    json_path: Path,
    kind: str,
    net: Callable[[Path, dict[str, Any]], nn.Module],
    write: Callable[..., dict[str, Any] | None],
) -> Path:
    """Adds network `kind` (the sidecar's `sequence` or `streaming` entry) to an exported model (NAME.json +
    NAME.onnx): `net(onnx_path, sidecar)` gives the torch network, `write` (write_sequence_model's signature) writes
    and checks the file; the batch model and every other sidecar field stay as they are. Returns the file's path."""
    json_path = Path(json_path)
    sidecar = dict(read_sidecar(json_path).json)
    sidecar.pop(kind, None)
    onnx_path = json_path.parent / sidecar["modelFile"]
    network = net(onnx_path, sidecar)
    entry = write(network, sidecar, onnx_path=onnx_path, feature_dimension=int(sidecar["featureDimension"]))
    if entry is None:
        raise SequenceExportError(f"{json_path}: its windows do not start on the network's stride; no {kind} model")
    sidecar[kind] = entry
    check_sidecar(sidecar, str(json_path))
    write_text_atomic(json_path, sidecar_json_text(sidecar))
    return json_path.parent / entry["modelFile"]


def add_sequence_model(json_path: Path) -> Path:
    """Adds NAME.sequence.onnx to an exported `default` network and names it in the sidecar (add_network)."""
    return add_network(json_path, "sequence", default_net_from_onnx, write_sequence_model)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument("sidecars", type=Path, nargs="+", help="NAME.json of exported DefaultNet models")
    for path in parser.parse_args(argv).sidecars:
        print(f"wrote {add_sequence_model(path)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
