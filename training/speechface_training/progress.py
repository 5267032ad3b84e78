"""One kind of progress bar for every long step: tqdm with its ETA, on standard error, only when that is a terminal.

Piped or redirected (CI logs, `2> log`, pytest's capture) nothing is drawn, so logs keep only what the commands
print. Every command's long loop goes through `progress_bar`, so they all look and behave alike:

    for clip in progress_bar(clips, desc="features", unit="clip"):
        ...
    with progress_bar(total=len(jobs), desc="prepare", unit="clip") as bar:
        bar.update(1)
"""

from __future__ import annotations

import sys
from collections.abc import Iterable
from typing import Any, TypeVar

T = TypeVar("T")

# `12/40 clip [00:03<00:07, 3.9 clip/s]`: done/total, elapsed<remaining (the ETA), rate.
BAR_FORMAT = "{desc}: {percentage:3.0f}%|{bar:24}| {n_fmt}/{total_fmt} {unit} [{elapsed}<{remaining}, {rate_fmt}]"


def progress_shown(enabled: bool = True) -> bool:
    """Whether a bar would be drawn now: asked for, and standard error is a terminal."""
    isatty = getattr(sys.stderr, "isatty", None)
    return enabled and callable(isatty) and bool(isatty())


def progress_bar(
    iterable: Iterable[T] | None = None,
    *,
    desc: str,
    unit: str,
    total: int | None = None,
    enabled: bool = True,
    **options: Any,
):
    """A tqdm bar over `iterable` (or a manual one of `total` steps), drawn only when `progress_shown(enabled)`."""
    from tqdm import tqdm

    return tqdm(
        iterable,
        desc=desc,
        unit=unit,
        total=total,
        file=sys.stderr,
        disable=not progress_shown(enabled),
        bar_format=BAR_FORMAT if (total is not None or hasattr(iterable, "__len__")) else None,
        dynamic_ncols=True,
        **options,
    )


def progress_write(text: str) -> None:
    """Prints a line above a drawn bar (or plainly, to standard output, when none is drawn)."""
    from tqdm import tqdm

    tqdm.write(text)
