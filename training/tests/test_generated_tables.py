"""Generated TypeScript tables are fresh: each generator, run again on the repository's own sources, writes exactly
the committed file (byte for byte, in the Prettier form the repository keeps).

- src/fap/fapTable.ts from speechface_training/reference/faps.tsv (scripts/generate-fap-table.py)
- src/face/canonicalFaceData.ts from reference/face_model_with_iris.obj and fdps.tsv
  (scripts/face/generate-canonical-face.py)
"""

import importlib.util
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def _generator(relative: str):
    spec = importlib.util.spec_from_file_location(Path(relative).stem.replace("-", "_"), ROOT / relative)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _assert_fresh(generated: str, committed: Path, generator: str) -> None:
    assert generated == committed.read_text(encoding="utf-8"), (
        f"{committed.relative_to(ROOT)} is not what {generator} writes from its sources: run "
        f"`python3 {generator}` and commit the result (never edit the generated file by hand)"
    )


def test_the_fap_table_is_generated_from_faps_tsv():
    generator = _generator("scripts/generate-fap-table.py")
    _assert_fresh(generator.fap_table_source(), ROOT / "src" / "fap" / "fapTable.ts", "scripts/generate-fap-table.py")


def test_the_fap_table_follows_a_change_of_faps_tsv(tmp_path):
    generator = _generator("scripts/generate-fap-table.py")
    changed = tmp_path / "faps.tsv"
    changed.write_text(generator.SOURCE.read_text(encoding="utf-8").replace("\topen_jaw\t", "\tlower_jaw\t", 1))
    assert "name: 'lower_jaw'" in generator.fap_table_source(changed)
    assert generator.fap_table_source(changed) != (ROOT / "src" / "fap" / "fapTable.ts").read_text(encoding="utf-8")


def test_the_canonical_face_data_is_generated_from_the_mediapipe_face_and_fdps_tsv():
    generator = _generator("scripts/face/generate-canonical-face.py")
    text, _ = generator.canonical_face_source()
    _assert_fresh(text, ROOT / "src" / "face" / "canonicalFaceData.ts", "scripts/face/generate-canonical-face.py")


@pytest.mark.parametrize("count", [1, 7, 300])
def test_number_arrays_are_filled_to_the_print_width_as_prettier_does(count):
    generator = _generator("scripts/face/generate-canonical-face.py")
    lines = generator.format_numbers([-1.234567] * count).split("\n")
    assert all(len(line) <= 120 for line in lines) and all(line.startswith("  ") for line in lines)
    assert sum(line.count(",") for line in lines) == count
    assert all(len(line) + len(" -1.23457,") > 120 for line in lines[:-1])  # no line could take one more
