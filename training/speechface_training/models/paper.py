"""The paper's network: a 3-layer BP (back-propagation) MLP, 108 inputs → 80 hidden → 5 outputs.

Chen et al. 2003, section 3.2: each frame has an 18-dimensional speech feature vector (16 mixed LPC/RASTA-PLP
coefficients + 2 prosodic parameters); 6 frames are stacked into a 108-dimensional input; 80 hidden nodes; 5 output
nodes that code the index of one of 29 face patterns in binary. We read "3 层反馈神经网络" as the classic BP
network of that time: sigmoid hidden and output units. The output bits are most significant first (contract).
"""

from __future__ import annotations

from dataclasses import dataclass

import torch
from torch import nn


@dataclass(frozen=True)
class PaperNetConfig:
    context_frames: int = 6  # stacked feature frames per input (the paper's "前后 6 帧")
    feature_dimension: int = 18  # 16 LPC/RASTA-PLP + F0 + energy
    hidden_units: int = 80  # the paper's hidden layer
    output_bits: int = 5  # 2**5 = 32 ≥ 29 patterns


class PaperNet(nn.Module):
    """features (B, context_frames, feature_dimension) → bit probabilities (B, output_bits) in [0, 1]."""

    def __init__(self, config: PaperNetConfig) -> None:
        super().__init__()
        self.config = config
        self.hidden = nn.Linear(config.context_frames * config.feature_dimension, config.hidden_units)
        self.output = nn.Linear(config.hidden_units, config.output_bits)

    def forward(self, features: torch.Tensor) -> torch.Tensor:
        flat = features.reshape(features.shape[0], -1)  # (B, 108)
        hidden = torch.sigmoid(self.hidden(flat))  # (B, 80)
        return torch.sigmoid(self.output(hidden))  # (B, 5)


def bits_for_patterns(pattern_count: int) -> int:
    """Number of binary outputs needed to code `pattern_count` pattern indices (at least 1)."""
    if pattern_count < 1:
        raise ValueError(f"pattern_count must be ≥ 1, got {pattern_count}")
    return max(1, (pattern_count - 1).bit_length())


def pattern_codes(pattern_indices: torch.Tensor, bits: int) -> torch.Tensor:
    """Integer pattern indices (N,) → binary codes (N, bits) as float 0/1, most significant bit first."""
    shifts = torch.arange(bits - 1, -1, -1, device=pattern_indices.device)
    return ((pattern_indices.long().unsqueeze(-1) >> shifts) & 1).float()
