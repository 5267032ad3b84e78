"""Speaker-independent speech-to-FAP networks with a phonetic side (issue 9): two designs, one contract.

Both read the `default` preset's window of causally normalised features (B, T, D) and emit FAPs in FAP units
(`decode.kind = "direct"`), so they export, run and are evaluated exactly like `default`. Both have a phone-class
head (`PHONE_CLASSES`, viseme-like groups of ARPAbet) trained on every labelled voice (GRID s1 through its
pocketsphinx alignment, the train-side Festival voices through their exact timings); what differs is what the FAP
head sees:

- `trunk` (a shared trunk): strided dilated convolutions as in `default` (models/default.py); the FAP head and the
  phone head both read the trunk's last hidden state (C,). The phone head shapes the trunk on voices without video.
- `posterior` (audio → phonetic posteriors → FAPs): the phone head predicts the class at `len(offsets)` times around
  the output frame (by default 80 ms before, at, and 40 and 80 ms after it, within the look-ahead); the FAP head
  sees only those softmax posteriors (offsets × classes) plus one learnt loudness value, a bottleneck that keeps
  the speaker out of the face.

The same weights run over a whole clip at once (`sequence_outputs`): position j of the trunk gives exactly what the
window starting at frame stride·j gives (as in `default`); training runs that way, the exported model per window.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import torch
from torch import nn

from speechface_training.models.default import DefaultNetConfig, StridedConvNet

# Viseme-like phone classes (ARPAbet, phones/timing.py): what the lips and jaw do, not what the tongue does.
PHONE_CLASSES: dict[str, tuple[str, ...]] = {
    "silence": ("SIL",),
    "bilabial": ("P", "B", "M"),
    "labiodental": ("F", "V"),
    "rounded": ("UW", "UH", "W", "OW", "OY"),
    "open": ("AA", "AE", "AO", "AW", "AY"),
    "mid": ("AH", "EH", "ER", "EY", "R"),
    "spread": ("IY", "IH", "Y"),
    "dental": ("TH", "DH"),
    "alveolar": ("T", "D", "N", "L", "S", "Z"),
    "postalveolar": ("SH", "ZH", "CH", "JH"),
    "velar": ("K", "G", "NG", "HH"),
}
CLASS_NAMES: tuple[str, ...] = tuple(PHONE_CLASSES)
PHONE_TO_CLASS: dict[str, int] = {
    phone: index for index, phones in enumerate(PHONE_CLASSES.values()) for phone in phones
}
ARCHITECTURES = ("trunk", "posterior")
BILABIAL_CLASS_NAME = "bilabial"  # the class whose frames the closure terms of the loss act on


@dataclass(frozen=True)
class PhoneticNetConfig(DefaultNetConfig):
    """`default`'s trunk (past/future frames, widths, dilations: models/default.py), plus the design and the phone
    head."""

    architecture: str = "trunk"  # "trunk" or "posterior" (module docstring)
    phone_classes: int = len(CLASS_NAMES)  # classes of the phone head
    phone_offsets_frames: tuple[int, ...] = field(default=(0,))  # output-frame-relative times of the phone head,
    # in feature frames (10 ms); `posterior` uses several, `trunk` one (the output frame itself)


class PhoneticNet(StridedConvNet):
    """features (B, window_frames, feature_dimension), normalised → FAP values (B, output_dimension) in FAP units."""

    def __init__(self, config: PhoneticNetConfig) -> None:
        if config.architecture not in ARCHITECTURES:
            raise ValueError(f"architecture {config.architecture!r}: choose one of {', '.join(ARCHITECTURES)}")
        super().__init__(config)
        if any(not -config.past_frames <= o <= config.future_frames for o in config.phone_offsets_frames):
            raise ValueError(f"phone offsets {config.phone_offsets_frames} must lie inside the window")
        c = config.channels
        offsets = len(config.phone_offsets_frames)
        self.phone_head = nn.Sequential(nn.Linear(c, c), nn.GELU(), nn.Linear(c, offsets * config.phone_classes))
        if config.architecture == "trunk":
            self.fap_head = nn.Sequential(nn.Linear(c, c), nn.GELU(), nn.Linear(c, config.output_dimension))
        else:
            self.loudness = nn.Linear(c, 1)
            self.fap_head = nn.Sequential(
                nn.Linear(offsets * config.phone_classes + 1, c), nn.GELU(), nn.Linear(c, config.output_dimension)
            )

    def heads(self, hidden: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """(n, C) hidden states → standardised FAPs (n, K) and phone logits (n, offsets, classes)."""
        offsets, classes = len(self.config.phone_offsets_frames), self.config.phone_classes
        logits = self.phone_head(hidden).reshape(-1, offsets, classes)
        if self.config.architecture == "trunk":
            return self.fap_head(hidden), logits
        posteriors = torch.softmax(logits, dim=-1).reshape(-1, offsets * classes)
        return self.fap_head(torch.cat([posteriors, self.loudness(hidden)], dim=1)), logits

    def forward(self, features: torch.Tensor) -> torch.Tensor:
        hidden = self.trunk(features.transpose(1, 2))[:, :, 0]  # (B, C): one position per window
        standardised, _ = self.heads(hidden)
        return standardised * self.output_std + self.output_mean  # (B, K) FAP units
