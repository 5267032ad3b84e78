"""The `default` network: a small stack of dilated 1-D convolutions whose receptive field is exactly the context
window, regressing continuous FAP values for the lips, jaw, brows, eyelids and head.

Why this shape:
- The contract gives the model a fixed window of normalised feature frames (B, T, D), so a stateless convolution
  over that window is the whole model: no recurrent state to carry in the browser.
- The first convolution pairs frames (kernel 2, stride 2: 10 ms frames → 20 ms steps); then "valid" (unpadded)
  convolutions, kernel 3, dilations 1, 2, 4, shrink the 15 steps to a single position: the window of
  T = 2·(1 + 2·(1+2+4)) = 30 frames is exactly the receptive field, every frame of it counts and nothing else.
- The same weights run over a whole clip at once (`forward_sequence_standardised`) give, at position j, exactly
  what the window starting at frame 2j gives; training runs that way (every frame of a clip in one pass, several
  times cheaper than one window per output frame), the exported model runs per window, a test checks they agree.
  This needs every window to start on an even frame: at 25 fps with a 10 ms hop the centres are c_n = 4n − 1.
- Outputs are de-standardised inside the network (`output_mean`, `output_std`, buffers set from the training
  targets), so the ONNX model emits FAP units directly (`decode.kind = "direct"`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import torch
from torch import nn


@dataclass(frozen=True)
class DefaultNetConfig:
    past_frames: int = 25  # feature frames before the centre frame in each window
    future_frames: int = 4  # feature frames after it (look-ahead; 4·10 ms + 12.5 ms = 52.5 ms of the 60 ms budget)
    feature_dimension: int = 39  # per-frame features of the `default` preset
    output_dimension: int = 29  # FAPs predicted
    channels: int = 64  # width of every convolution
    input_stride: int = 2  # frames per step of the first convolution (its kernel too)
    dilations: tuple[int, ...] = field(default=(1, 2, 4))  # one residual conv block each, kernel 3, unpadded
    dropout: float = 0.1  # in training only

    @property
    def window_frames(self) -> int:
        return self.past_frames + 1 + self.future_frames

    @property
    def receptive_field(self) -> int:
        """Feature frames one output sees."""
        return self.input_stride * (1 + 2 * sum(self.dilations))


class _ResidualConv(nn.Module):
    """x (B, C, L) → (B, C, L − 2·dilation): x cropped + GELU(BN(conv(x)))."""

    def __init__(self, channels: int, dilation: int, dropout: float) -> None:
        super().__init__()
        self.dilation = dilation
        self.conv = nn.Conv1d(channels, channels, kernel_size=3, dilation=dilation)
        self.norm = nn.BatchNorm1d(channels)
        self.drop = nn.Dropout(dropout)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        d = self.dilation
        return x[:, :, d : x.shape[2] - d] + self.drop(nn.functional.gelu(self.norm(self.conv(x))))


class StridedConvNet(nn.Module):
    """What `DefaultNet` and models/phonetic.PhoneticNet share: the strided input convolution and the dilated
    residual blocks over a window that is exactly their receptive field, and the (K,) output statistics (buffers
    `output_mean`, `output_std`, FAP units) that turn standardised outputs into FAP units inside the model.
    `config` is a DefaultNetConfig (models/phonetic.PhoneticNetConfig extends it)."""

    def __init__(self, config: DefaultNetConfig) -> None:
        super().__init__()
        if config.window_frames != config.receptive_field:
            raise ValueError(
                f"window of {config.window_frames} frames ≠ receptive field {config.receptive_field}: "
                "choose past_frames + 1 + future_frames = input_stride·(1 + 2·sum(dilations))"
            )
        self.config = config
        stride = config.input_stride
        self.input = nn.Conv1d(config.feature_dimension, config.channels, kernel_size=stride, stride=stride)
        self.blocks = nn.Sequential(*[_ResidualConv(config.channels, d, config.dropout) for d in config.dilations])
        self.register_buffer("output_mean", torch.zeros(config.output_dimension))  # (K,) FAP units
        self.register_buffer("output_std", torch.ones(config.output_dimension))  # (K,) FAP units

    def set_output_statistics(self, mean: torch.Tensor, std: torch.Tensor) -> None:
        """Targets are learnt standardised; these (K,) statistics in FAP units undo that inside the model."""
        self.output_mean.copy_(mean)
        self.output_std.copy_(std)

    def trunk(self, sequence: torch.Tensor) -> torch.Tensor:
        """(B, D, L) frames → (B, C, P) hidden states; position j sees frames [stride·j, stride·j + T)."""
        return self.blocks(self.input(sequence))


class DefaultNet(StridedConvNet):
    """features (B, window_frames, feature_dimension), normalised → FAP values (B, output_dimension) in FAP units."""

    def __init__(self, config: DefaultNetConfig) -> None:
        super().__init__(config)
        self.head = nn.Sequential(
            nn.Linear(config.channels, config.channels),
            nn.GELU(),
            nn.Linear(config.channels, config.output_dimension),
        )

    def forward_standardised(self, features: torch.Tensor) -> torch.Tensor:
        hidden = self.trunk(features.transpose(1, 2))[:, :, 0]  # (B, C): one position per window
        return self.head(hidden)  # (B, K)

    def forward(self, features: torch.Tensor) -> torch.Tensor:
        return self.forward_standardised(features) * self.output_std + self.output_mean  # (B, K) FAP units
