"""An example per command, shown at the end of its `--help` (the argparse epilog that cli.py builds).

Paths are those the training README uses (run from training/: prepared data and runs under work/, reports under
reports/). A command without an entry here gets no example; tests/test_cli_help.py checks that every one has one.
"""

from __future__ import annotations

PROG = "python -m speechface_training"

EXAMPLES: dict[str, tuple[str, ...]] = {
    "info": (f"{PROG} info",),
    "prepare": (
        f"nice -n 10 {PROG} prepare --videos ../../shared/data/grid-s1/video --out work/grid-s1 --workers 2",
        f"nice -n 10 {PROG} prepare --videos ../../shared/data/grid-s1/video --out work/grid-s1 --engine ray",
    ),
    "train": (
        f"nice -n 10 {PROG} train --preset default --prepared work/grid-s1 --out work/runs/default",
        f"nice -n 10 {PROG} train --preset paper --prepared work/grid-s1 --out work/runs/paper "
        "--patterns reports/patterns-grid-s1.json",
    ),
    "export": (
        f"{PROG} export --run work/runs/default --out ../public/models --name default --card",
        f"{PROG} export --random-fixture paper --out ../tests/fixtures/models",
    ),
    "cluster": (f"nice -n 10 {PROG} cluster --prepared work/grid-s1 --out work/patterns --name grid-s1",),
    "evaluate": (
        f"nice -n 10 {PROG} evaluate --prepared work/grid-s1 --model ../public/models/default.json "
        "--model ../public/models/paper.json --out reports --name grid-s1 --stem evaluation-grid-s1",
    ),
    "golden": (f"{PROG} golden --out ../tests/fixtures/golden",),
    "features": (
        f"{PROG} features ../tests/fixtures/audio/grid-s1-bbaf3s.wav --preset default --out work/features",
        f"nice -n 10 {PROG} features --prepared work/grid-s1 --preset default --engine ray",
    ),
    "synthesize": (f"{PROG} synthesize --engine festival --voices held-out --out work/voices",),
    "align": (
        f"nice -n 10 {PROG} align --grid ../../shared/data/grid-s1 --out work/alignments",
        f"nice -n 10 {PROG} align --grid ../../shared/data/grid-s1 --out work/alignments --ray-address 10.0.0.5:6379",
    ),
    "closure": (f"{PROG} closure --model ../public/models/default.json --voices held-out --out work/closure",),
    "phonetic": (
        f"nice -n 10 {PROG} phonetic --design trunk --lookahead 0.060 --prepared work/grid-s1 "
        "--alignments work/alignments/grid-s1 --voices train --out work/runs/live-trunk",
    ),
}


def example_epilog(name: str) -> str | None:
    """`Example:` and the command's example lines, indented, or None when it has none."""
    lines = EXAMPLES.get(name)
    return None if not lines else "Example:\n" + "\n".join(f"  {line}" for line in lines)
