"""The streaming model: a convolutional network exported a third time, carrying its convolutions' state.

The sequence model (sequence_export.py) computes each layer once per frame of a run, but a live stream has one new
output frame per call: each call is one window, all 30 frames again, the trunk computed over 38 positions to keep 1.
`NAME.streaming.onnx` takes only the frames that are new since the last call and the state the last call left: per
residual block, the last `2·dilation` positions of its input (kernel 3, dilation d), concatenated along time into one
tensor, so a call has two inputs and two outputs (each tensor costs onnxruntime-web about 10 µs a call). Its
convolutions are matrix products over their taps, time-major: onnxruntime-web's Conv kernel costs 30–60 µs a call at
these sizes where a Gemm costs 2–3 (measured in Node, 2026-12-22), and the state then needs no transposes.

- Batch 1 only (a stream's calls), every other size fixed but the frame count: onnxruntime then runs no shape
  arithmetic, which costs as much as the network at one window per call.
- Inputs `features` (1, L, D) normalised frames, L a multiple of the input stride, and `state` (1, S, C),
  S = Σ 2·d over the blocks (14 for dilations 1, 2, 4), blocks in order, oldest position first, C channels.
- Outputs `output` (1, P, K) FAP units and `next_state` (1, S, C). With n = L / stride new trunk positions and
  step = framesPerOutput / stride, output p is the trunk position n − 1 − step·(P − 1 − p), P = ceil(n / step): the
  last output is the window that ends with the last frame fed.
- A stream's first call (or any call not continuing the one before) feeds the whole run of a sequence segment,
  T + framesPerOutput·(P' − 1) frames, with a zero state: its last P' outputs are the segment's windows (every
  earlier one reads the zero state) and `next_state` is exact, since the receptive field fits in the run. A call
  that continues feeds the framesPerOutput·P' new frames; all of its P' outputs are windows.

`export_model` (export.py) writes it beside the sequence model; `add_streaming_model` adds it to a model already
exported from its `train` folder (`--run`), and either way it is checked against the batch ONNX first.

    python -m speechface_training.streaming_export public/models/live.json --run work/runs/ship3-live
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

import numpy as np
import torch
from torch import nn

from speechface_training.atomic import PARTIAL_SUFFIX, replace_atomic
from speechface_training.sequence_export import (
    add_network,
    default_net_from_onnx,
    max_scaled_difference,
    random_check_run,
    sequence_frames_per_output,
)

INPUT_NAME = "features"
STATE_NAME = "state"
OUTPUT_NAME = "output"
NEXT_STATE_NAME = "next_state"
STREAMING_SUFFIX = ".streaming.onnx"
# streaming ONNX vs batch ONNX: the sequence model's tolerance (float32 sums in another order), 3e-5 · (1 + rms_k)
STREAMING_TOLERANCE = 3e-5


class StreamingExportError(RuntimeError):
    """The streaming model could not be written or does not equal the batch model; the message says why."""


def state_positions(net: nn.Module) -> int:
    """S: trunk positions the state keeps, Σ 2·dilation over the residual blocks."""
    return sum(2 * block.dilation for block in net.blocks)


def _as_linear(conv: nn.Conv1d, norm: nn.Module) -> nn.Linear:
    """`conv` (C_out, C_in, k), then `norm` (an eval BatchNorm1d, or Identity where the exporter folded it) → one
    Linear over the k taps side by side, (…, k·C_in) → (…, C_out), tap 0 first: a matrix product instead of a
    convolution, which onnxruntime-web runs in a fraction of the time at a few positions per call."""
    weight = conv.weight.detach().permute(0, 2, 1).reshape(conv.out_channels, -1)  # (C_out, k·C_in)
    bias = conv.bias.detach().clone()  # (C_out,)
    if isinstance(norm, nn.BatchNorm1d):
        scale = norm.weight.detach() / torch.sqrt(norm.running_var + norm.eps)  # (C_out,)
        weight = weight * scale[:, None]
        bias = (bias - norm.running_mean) * scale + norm.bias.detach()
    linear = nn.Linear(weight.shape[1], weight.shape[0])
    with torch.no_grad():
        linear.weight.copy_(weight)
        linear.bias.copy_(bias)
    return linear


class StreamingNet(nn.Module):
    """(features (1, L, D), state (1, S, C)) → (output (1, P, K) FAP units, next_state (1, S, C)).

    Time-major throughout, every convolution a Linear over its taps (`_as_linear`): the same arithmetic as `net`'s
    trunk, in the layout a frame-by-frame stream has."""

    def __init__(self, net: nn.Module, frames_per_output: int) -> None:
        super().__init__()
        self.net = net
        self.stride = net.config.input_stride
        self.step = frames_per_output // self.stride  # trunk positions per output frame
        self.input = _as_linear(net.input, nn.Identity())  # (…, stride·D) → (…, C)
        self.taps = nn.ModuleList([_as_linear(block.conv, block.norm) for block in net.blocks])  # (…, 3C) → (…, C)
        self.dilations = [block.dilation for block in net.blocks]

    def forward(self, features: torch.Tensor, state: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        # Batch 1 and slices counted from the end: every shape in the graph is a constant but the frame count, so
        # onnxruntime runs no shape arithmetic (each small kernel costs onnxruntime-web ~2 µs a call: at one window
        # per call the kernels, not the arithmetic, are the cost).
        paired = features.reshape(1, -1, self.stride * self.net.config.feature_dimension)  # (1, n, stride·D)
        hidden = self.input(paired)  # (1, n, C) the new positions
        kept = []
        offset = 0
        for taps, dilation in zip(self.taps, self.dilations, strict=True):
            history = 2 * dilation  # (kernel − 1)·dilation positions
            joined = torch.cat([state[:, offset : offset + history], hidden], dim=1)  # (1, history + n, C)
            kept.append(joined[:, -history:])
            # Tap t of output i reads joined[i + t·dilation]: the slice [t·d, len − (2 − t)·d).
            stacked = torch.cat([joined[:, :-history], joined[:, dilation:-dilation], joined[:, history:]], dim=2)
            hidden = joined[:, dilation:-dilation] + nn.functional.gelu(taps(stacked))  # (1, n, C), centre crop + conv
            offset += history
        # Positions n − 1, n − 1 − step, …, oldest first: every step-th counted from the newest.
        picked = hidden.flip(1)[:, :: self.step].flip(1)  # (1, P, C)
        flat = picked.reshape(-1, self.net.config.channels)  # (P, C)
        standardised = self.net.heads(flat)[0] if hasattr(self.net, "heads") else self.net.head(flat)  # (P, K)
        outputs = standardised * self.net.output_std + self.net.output_mean  # (P, K) FAP units
        return outputs.reshape(1, -1, self.net.config.output_dimension), torch.cat(kept, dim=1)


def streaming_path(onnx_path: Path) -> Path:
    """NAME.onnx → NAME.streaming.onnx beside it."""
    return onnx_path.with_name(onnx_path.name.removesuffix(".onnx") + STREAMING_SUFFIX)


def export_streaming_onnx(model: nn.Module, *, frames_per_output: int, path: Path) -> int:
    """Write the streaming model of `model` at `path`; returns S, the state's positions."""
    from speechface_training.export import ONNX_OPSET

    streaming = StreamingNet(model.eval(), frames_per_output).eval()
    positions = state_positions(model)
    features = torch.zeros(1, frames_per_output, model.config.feature_dimension)
    state = torch.zeros(1, positions, model.config.channels)
    path.parent.mkdir(parents=True, exist_ok=True)
    finished = path.with_name(f".{path.name}.export{PARTIAL_SUFFIX}")  # moved into place once whole
    torch.onnx.export(
        streaming,
        (features, state),
        str(finished),
        input_names=[INPUT_NAME, STATE_NAME],
        output_names=[OUTPUT_NAME, NEXT_STATE_NAME],
        dynamic_axes={
            INPUT_NAME: {1: "frames"},
            OUTPUT_NAME: {1: "outputs"},
        },
        opset_version=ONNX_OPSET,
        dynamo=False,  # as write_onnx: the TorchScript exporter, one file, small graph
    )
    replace_atomic(finished, path)
    return positions


def run_streaming(
    session: Any, frames: np.ndarray, *, window_frames: int, frames_per_output: int, state_shape: tuple[int, int]
) -> np.ndarray:
    """(L, D) frames, L = T + k·(P − 1) → the P window outputs (P, K) as a stream computes them: one priming call on
    the first window with a zero state, then calls of 1 or 3 windows' new frames carrying the state."""
    state = np.zeros((1, *state_shape), dtype=np.float32)  # (1, S, C)
    first = frames[None, :window_frames].astype(np.float32)  # (1, T, D)
    outputs, state = session.run([OUTPUT_NAME, NEXT_STATE_NAME], {INPUT_NAME: first, STATE_NAME: state})
    results = [outputs[0, -1:]]  # (1, K): the window; earlier outputs read the zero state
    start = window_frames
    calls = 0
    while start < frames.shape[0]:
        windows = 1 if calls % 2 == 0 else 3  # both call shapes a runtime makes
        new = frames[None, start : start + windows * frames_per_output].astype(np.float32)  # (1, k·w, D)
        outputs, state = session.run([OUTPUT_NAME, NEXT_STATE_NAME], {INPUT_NAME: new, STATE_NAME: state})
        results.append(outputs[0])  # (w, K)
        start += new.shape[1]
        calls += 1
    return np.concatenate(results)


def max_streaming_batch_difference(
    batch_onnx: Path,
    streaming_onnx: Path,
    *,
    window_frames: int,
    feature_dimension: int,
    frames_per_output: int,
    state_shape: tuple[int, int],
) -> float:
    """Largest |streaming − batch| / (1 + rms_k) over a seeded random run of frames, both through onnxruntime."""
    import onnxruntime

    sequence, expected = random_check_run(
        batch_onnx,
        window_frames=window_frames,
        feature_dimension=feature_dimension,
        frames_per_output=frames_per_output,
        seed=8765,
    )
    streamed = onnxruntime.InferenceSession(str(streaming_onnx), providers=["CPUExecutionProvider"])
    actual = run_streaming(
        streamed, sequence, window_frames=window_frames, frames_per_output=frames_per_output, state_shape=state_shape
    )  # (P, K)
    if actual.shape != expected.shape:
        raise StreamingExportError(f"the streaming model gave {actual.shape}, expected {expected.shape}")
    return max_scaled_difference(actual, expected)


def write_streaming_model(
    model: nn.Module, sidecar: dict[str, Any], *, onnx_path: Path, feature_dimension: int
) -> dict[str, Any] | None:
    """Write NAME.streaming.onnx beside the batch model `onnx_path` and return the sidecar's `streaming` entry, or
    None (and write nothing) when the network has no sequence form. Raises StreamingExportError if it ≠ the batch."""
    step = sequence_frames_per_output(model, sidecar["features"], sidecar["output"]["frameRateHz"])
    if step is None:
        return None
    path = streaming_path(onnx_path)
    positions = export_streaming_onnx(model, frames_per_output=step, path=path)
    state_shape = (positions, int(model.config.channels))
    difference = max_streaming_batch_difference(
        onnx_path,
        path,
        window_frames=int(sidecar["input"]["shape"][1]),
        feature_dimension=feature_dimension,
        frames_per_output=step,
        state_shape=state_shape,
    )
    if not difference <= STREAMING_TOLERANCE:
        path.unlink(missing_ok=True)
        raise StreamingExportError(
            f"the streaming model differs from the batch model by {difference:.3g} (> {STREAMING_TOLERANCE}): "
            "not written"
        )
    return {"modelFile": path.name, "framesPerOutput": step, "stateShape": list(state_shape)}


def add_streaming_model(json_path: Path, run_dir: Path | None = None) -> Path:
    """Adds NAME.streaming.onnx to an exported model (NAME.json + NAME.onnx) and names it in the sidecar; every other
    file and field stays. The network comes from its `train` folder `run_dir`, or (a `default` network) from the batch
    ONNX's own weights. Returns the streaming model's path."""
    from speechface_training.export import from_run  # export imports this module

    def network(onnx_path: Path, sidecar: dict[str, Any]) -> nn.Module:
        return from_run(run_dir)[0] if run_dir is not None else default_net_from_onnx(onnx_path, sidecar)

    return add_network(json_path, "streaming", network, write_streaming_model)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument("sidecar", type=Path, help="NAME.json of an exported convolutional model")
    parser.add_argument("--run", type=Path, help="its `train` output folder (needed for all but `default` networks)")
    arguments = parser.parse_args(argv)
    print(f"wrote {add_streaming_model(arguments.sidecar, arguments.run)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
