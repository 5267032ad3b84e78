"""`write_goldens` writes each golden atomically: a write cut short leaves the previous file whole.

The write is cut short for real: the writing process runs with a file-size limit (RLIMIT_FSIZE, SIGXFSZ ignored), so
the first golden's bytes fail with EFBIG part-way, as on a full disk.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

resource = pytest.importorskip("resource")  # POSIX only

from speechface_training.features import PRESET_NAMES  # noqa: E402
from speechface_training.golden import GOLDEN_SIGNAL_NAMES, golden_file_name  # noqa: E402

# Far below one golden file (the base64 arrays of a signal are tens of kB), far above the old file.
FILE_SIZE_LIMIT_BYTES = 4096

WRITE_UNDER_LIMIT = f"""
import resource, signal, sys
from pathlib import Path
signal.signal(signal.SIGXFSZ, signal.SIG_IGN)  # a write past the limit fails with EFBIG instead of killing
resource.setrlimit(resource.RLIMIT_FSIZE, ({FILE_SIZE_LIMIT_BYTES}, resource.getrlimit(resource.RLIMIT_FSIZE)[1]))
from speechface_training.golden import write_goldens
write_goldens(Path(sys.argv[1]))
"""


def test_a_golden_write_cut_short_leaves_the_previous_file_intact(tmp_path: Path):
    first = tmp_path / golden_file_name(PRESET_NAMES[0], GOLDEN_SIGNAL_NAMES[0])
    previous = '{"the previous golden": true}\n'
    first.write_text(previous, encoding="utf-8")
    run = subprocess.run(
        [sys.executable, "-c", WRITE_UNDER_LIMIT, str(tmp_path)], capture_output=True, text=True, timeout=300
    )
    assert run.returncode != 0 and "File too large" in run.stderr, run.stderr[-2000:]
    assert first.read_text(encoding="utf-8") == previous
    assert sorted(path.name for path in tmp_path.iterdir()) == [first.name]  # no partial file left either
