"""A sanity figure of one prepared clip: jaw, inner lips, eyelids and head rotation over time, with its words.

    python -m speechface_training.video.sanity_plot PREPARED_DIR CLIP_NAME OUT.png [--align FILE.align]

The alignment (optional) is GRID's: `start end word` per line, times in 1/25000 s.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from speechface_training.video.prepared_dataset import load_prepared_clip

GRID_ALIGN_TICKS_PER_S = 25000.0


def read_grid_alignment(path: Path) -> list[tuple[float, float, str]]:
    """(start s, end s, word) per line of a GRID .align file."""
    words = []
    for line in path.read_text(encoding="utf-8").splitlines():
        start, end, word = line.split()
        words.append((int(start) / GRID_ALIGN_TICKS_PER_S, int(end) / GRID_ALIGN_TICKS_PER_S, word))
    return words


def plot_prepared_clip(npz_path: Path, out_png: Path, *, align: Path | None = None) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    clip = load_prepared_clip(npz_path)
    times_s = clip.frame_times_s
    panels = [
        ("jaw (MNS/1024)", [(3, "FAP3 open_jaw")]),
        ("inner lips (MNS/1024)", [(4, "FAP4 lower_t_midlip"), (5, "FAP5 raise_b_midlip")]),
        ("upper eyelids (IRISD/1024)", [(19, "FAP19 close_t_l_eyelid"), (20, "FAP20 close_t_r_eyelid")]),
        ("head (1e-5 rad)", [(48, "FAP48 pitch"), (49, "FAP49 yaw"), (50, "FAP50 roll")]),
    ]
    figure, axes = plt.subplots(len(panels) + 1, 1, figsize=(10, 9), sharex=True)
    words = read_grid_alignment(align) if align else []
    for axis, (label, faps) in zip(axes, panels, strict=False):
        for fap, name in faps:
            axis.plot(times_s, clip.fap_column(fap), label=name, linewidth=1.2)
        axis.axhline(0.0, color="0.6", linewidth=0.6)
        axis.set_ylabel(label, fontsize=8)
        axis.legend(fontsize=7, loc="upper right")
        for start_s, end_s, word in words:
            if word != "sil":
                axis.axvspan(start_s, end_s, color="0.92", zorder=0)
    axes[-1].plot(times_s, clip.confidence, color="k", linewidth=1.0, label="confidence")
    axes[-1].scatter(times_s[clip.neutral_frames], np.zeros(clip.neutral_frames.size), s=8, label="neutral frames")
    axes[-1].set_ylim(-0.05, 1.05)
    axes[-1].set_ylabel("confidence", fontsize=8)
    axes[-1].legend(fontsize=7, loc="lower right")
    for start_s, end_s, word in words:
        axes[0].text((start_s + end_s) / 2, axes[0].get_ylim()[1], word, ha="center", va="bottom", fontsize=8)
    axes[-1].set_xlabel("time (s, audio clock)")
    fapu = ", ".join(f"{name} {value:.2f} cm" for name, value in clip.fapu.items())
    figure.suptitle(f"{clip.name}: FAPs tracked from video ({fapu})", fontsize=9)
    figure.tight_layout()
    out_png.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(out_png, dpi=110)
    plt.close(figure)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument("prepared", type=Path)
    parser.add_argument("clip")
    parser.add_argument("out", type=Path)
    parser.add_argument("--align", type=Path, default=None)
    args = parser.parse_args()
    plot_prepared_clip(args.prepared / "clips" / f"{args.clip}.npz", args.out, align=args.align)


if __name__ == "__main__":
    main()
