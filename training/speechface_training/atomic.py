"""Atomic file writes: a reader (or a resumed run) sees the old file or the whole new one, never a part.

Every cache entry, checkpoint, record and model file the package writes goes through here: the bytes go to a
temporary file in the target's own folder (so the final rename never crosses file systems), are flushed and
fsynced, and `os.replace` puts them in place; the folder is fsynced too, so the rename survives a power cut. An
exception mid-write (a full disk, Ctrl-C) removes the temporary file and leaves the target as it was. A run
killed outright can leave a temporary `.NAME.*.partial`, which no reader ever opens and `remove_partials` clears.
"""

from __future__ import annotations

import contextlib
import json
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import IO, Any

PARTIAL_SUFFIX = ".partial"


def _fsync_folder(folder: Path) -> None:
    try:
        descriptor = os.open(folder, os.O_RDONLY)
    except OSError:  # a platform without folder handles: the rename is still atomic
        return
    try:
        os.fsync(descriptor)
    except OSError:
        pass
    finally:
        os.close(descriptor)


@contextlib.contextmanager
def atomic_writer(path: Path | str) -> Iterator[IO[bytes]]:
    """`with atomic_writer(path) as handle: ...` writes `path` atomically (binary handle)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    descriptor, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=PARTIAL_SUFFIX)
    try:
        with os.fdopen(descriptor, "wb") as handle:
            yield handle
            handle.flush()
            os.fsync(handle.fileno())
        os.replace(temporary, path)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise
    _fsync_folder(path.parent)


def write_bytes_atomic(path: Path | str, data: bytes) -> None:
    with atomic_writer(path) as handle:
        handle.write(data)


def write_text_atomic(path: Path | str, text: str) -> None:
    write_bytes_atomic(path, text.encode("utf-8"))


def write_json_atomic(path: Path | str, value: Any, *, indent: int | None = 1, allow_nan: bool = True) -> None:
    write_text_atomic(path, json.dumps(value, indent=indent, allow_nan=allow_nan) + "\n")


def replace_atomic(finished: Path | str, path: Path | str) -> None:
    """Move a file another program wrote completely (e.g. ffmpeg's output) into place: fsync, then os.replace."""
    with open(finished, "rb+") as handle:
        os.fsync(handle.fileno())
    os.replace(finished, path)
    _fsync_folder(Path(path).parent)


def remove_partials(folder: Path | str) -> int:
    """Delete the temporary files an interrupted run left in `folder`; returns how many."""
    removed = 0
    for leftover in Path(folder).glob(f".*{PARTIAL_SUFFIX}"):
        leftover.unlink(missing_ok=True)
        removed += 1
    return removed
