"""The `default` network: a small dilated 1-D convolution over a window of past (and a few future) feature frames
that regresses continuous FAP values for the lips, jaw, brows, eyelids and head.

Why this shape: the contract gives the model a fixed window of normalised feature frames (B, T, D), so a stateless
convolution over that window is the whole model (no recurrent state to carry in the browser). Dilations 1, 2, 4, 8
give a receptive field of 31 frames, so the window (typically 25-35 frames) is covered. The head reads the frame
at the window's centre position (the output frame's time) plus a mean over the window, and maps to FAPs.

Outputs are de-standardised inside the network (`output_mean`, `output_std`, buffers set from the training targets)
so the ONNX model emits FAP units directly (`decode.kind = "direct"`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import torch
from torch import nn


@dataclass(frozen=True)
class DefaultNetConfig:
    past_frames: int = 24  # feature frames before the centre frame in each window
    future_frames: int = 2  # feature frames after it (look-ahead; the budget is 60 ms in total)
    feature_dimension: int = 18  # per-frame features of the `default` preset
    output_dimension: int = 29  # FAPs predicted
    channels: int = 64  # width of every convolution
    dilations: tuple[int, ...] = field(default=(1, 2, 4, 8))  # one residual conv block per entry, kernel 3
    dropout: float = 0.1  # in training only

    @property
    def window_frames(self) -> int:
        return self.past_frames + 1 + self.future_frames


class _ResidualConv(nn.Module):
    def __init__(self, channels: int, dilation: int, dropout: float) -> None:
        super().__init__()
        self.conv = nn.Conv1d(channels, channels, kernel_size=3, dilation=dilation, padding=dilation)
        self.norm = nn.BatchNorm1d(channels)
        self.drop = nn.Dropout(dropout)

    def forward(self, x: torch.Tensor) -> torch.Tensor:  # (B, C, T) → (B, C, T)
        return x + self.drop(torch.nn.functional.gelu(self.norm(self.conv(x))))


class DefaultNet(nn.Module):
    """features (B, window_frames, feature_dimension), normalised → FAP values (B, output_dimension) in FAP units."""

    def __init__(self, config: DefaultNetConfig) -> None:
        super().__init__()
        self.config = config
        self.input = nn.Conv1d(config.feature_dimension, config.channels, kernel_size=1)
        self.blocks = nn.Sequential(*[_ResidualConv(config.channels, d, config.dropout) for d in config.dilations])
        self.head = nn.Sequential(
            nn.Linear(2 * config.channels, config.channels),
            nn.GELU(),
            nn.Linear(config.channels, config.output_dimension),
        )
        self.register_buffer("output_mean", torch.zeros(config.output_dimension))  # (K,) FAP units
        self.register_buffer("output_std", torch.ones(config.output_dimension))  # (K,) FAP units

    def set_output_statistics(self, mean: torch.Tensor, std: torch.Tensor) -> None:
        """Targets are learnt standardised; these (K,) statistics in FAP units undo that inside the model."""
        self.output_mean.copy_(mean)
        self.output_std.copy_(std)

    def forward_standardised(self, features: torch.Tensor) -> torch.Tensor:
        x = self.input(features.transpose(1, 2))  # (B, C, T)
        x = self.blocks(x)  # (B, C, T)
        centre = x[:, :, self.config.past_frames]  # (B, C): the output frame's own time
        pooled = x.mean(dim=2)  # (B, C): the whole context
        return self.head(torch.cat([centre, pooled], dim=1))  # (B, K) standardised

    def forward(self, features: torch.Tensor) -> torch.Tensor:
        return self.forward_standardised(features) * self.output_std + self.output_mean  # (B, K) FAP units
