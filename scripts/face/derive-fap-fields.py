"""Derives the default face's mouth FAP displacement fields from real tracked motion (GRID s1, train split).

For every frame of the prepared clips (training/work/grid-s1/, pose-removed MediaPipe landmarks and FAPs), the
landmark displacements from the clip's neutral face are regressed (ridge) on the mouth FAPs, each expressed as
its feature point's displacement in cm (FAP × FAPU0 / 1024, FAPU0 of that clip). The coefficients are
dimensionless: how far each landmark moves per cm of the FAP's feature point. The face multiplies them by its own
FAPU0. Fields are made left/right symmetric and written to src/face/dataFapFields.ts with the fit's figures.

Development data only: the generated module is what ships; nothing reads the data at run time. The face loads it
only for `Mpeg4Face.create({ fields: 'data' })` (a dynamic import).

Inputs (outside the repository, so the shipped module cannot be rebuilt from a checkout alone):
- training/work/grid-s1/: the GRID corpus' speaker-1 videos (CC BY 4.0, downloaded by hand from the corpus' site)
  prepared by `training/.venv/bin/python -m speechface_training prepare --videos GRID_S1_VIDEOS --out
  training/work/grid-s1` (train and val splits as the training package makes them);
- training/speechface_training/reference/canonical_face_model.obj (in the repository).
Run: nice -n 10 training/.venv/bin/python scripts/face/derive-fap-fields.py \
     && npx prettier --write src/face/dataFapFields.ts scripts/face/data-fap-fields.manifest.json
It also writes scripts/face/data-fap-fields.manifest.json (landmarks per FAP, a digest of the coefficients, the
fit's figures); tests/unit/face/dataFapFields.test.ts checks the shipped module against that manifest.
"""

from __future__ import annotations

import hashlib
import json
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "training"))
from speechface_training.video.prepared_dataset import iter_prepared  # noqa: E402

DATA = ROOT / "training" / "work" / "grid-s1"
OUT = ROOT / "src" / "face" / "dataFapFields.ts"
MANIFEST = ROOT / "scripts" / "face" / "data-fap-fields.manifest.json"
CANONICAL = ROOT / "training" / "speechface_training" / "reference" / "canonical_face_model.obj"

# Regressors: every mouth FAP the prepared data has (jaw included, so that the lip fields do not absorb it).
MOUTH_FAPS = [
    3,
    4,
    5,
    6,
    7,
    8,
    9,
    10,
    11,
    12,
    13,
    14,
    15,
    16,
    17,
    18,
    51,
    52,
    53,
    54,
    55,
    56,
    57,
    58,
    59,
    60,
]
# Fields written out: the lip FAPs (the jaw, 3/14/15, is a bone on the face).
FIELD_FAPS = [
    4,
    5,
    6,
    7,
    8,
    9,
    10,
    11,
    12,
    13,
    16,
    17,
    18,
    51,
    52,
    53,
    54,
    55,
    56,
    57,
    58,
    59,
    60,
]
MIRROR_FAP = {
    6: 7,
    7: 6,
    8: 9,
    9: 8,
    10: 11,
    11: 10,
    12: 13,
    13: 12,
    53: 54,
    54: 53,
    55: 56,
    56: 55,
    57: 58,
    58: 57,
    59: 60,
    60: 59,
}
MIRROR_FAP.update({fap: fap for fap in (3, 4, 5, 14, 16, 17, 18, 51, 52)})
FAPU_OF = {
    3: "MNS",
    14: "MNS",
    15: "MW",
    6: "MW",
    7: "MW",
    53: "MW",
    54: "MW",
}  # the rest: MNS
RIDGE = 1e-8  # cm² per frame: numerical only. A real ridge spreads a FAP's own motion over its correlated neighbours
FRAME_STRIDE = 2  # every second frame: neighbours at 25 fps carry little new information
KEEP_ABOVE = 0.04  # coefficients below this (cm per cm) are dropped from the generated module
BELOW_Y_CM = -1.0  # only landmarks below the nose (canonical y, cm): the mouth FAPs move nothing above it
LANDMARKS = 468  # face landmarks (the iris landmarks do not move with the mouth)


def load(split: str) -> tuple[np.ndarray, np.ndarray, int]:
    """(F, X, clips): F (N, K) FDP displacements in cm, X (N, 468*3) landmark displacements in cm."""
    features, targets, clips = [], [], 0
    for clip in iter_prepared(DATA, split=split):
        ids = list(map(int, clip.fap_ids))
        columns = [ids.index(fap) for fap in MOUTH_FAPS]
        fapu = np.array(
            [clip.fapu[FAPU_OF.get(fap, "MNS") + "0"] for fap in MOUTH_FAPS],
            dtype=np.float64,
        )
        valid = np.asarray(clip.valid, bool)[::FRAME_STRIDE]
        faps = np.asarray(clip.faps, np.float64)[::FRAME_STRIDE][valid][:, columns]  # (T, K) FAP units
        moved = np.asarray(clip.landmarks, np.float64)[::FRAME_STRIDE][valid][:, :LANDMARKS]  # (T, 468, 3) cm
        displacement = (moved - np.asarray(clip.neutral_landmarks, np.float64)[None, :LANDMARKS]).reshape(len(faps), -1)
        keep = np.isfinite(faps).all(axis=1) & np.isfinite(displacement).all(axis=1)
        features.append(faps[keep] * fapu / 1024.0)
        targets.append(displacement[keep])
        clips += 1
    return np.concatenate(features), np.concatenate(targets), clips


def fields_digest(fields: dict[int, list[float]]) -> str:
    """sha256 of the fields as `fap:landmark,dx,dy,dz,...;...` with d in integer thousandths (formatting-proof).

    tests/unit/face/dataFapFields.test.ts computes the same digest from the TypeScript module.
    """
    parts = []
    for fap in sorted(fields):
        values = fields[fap]
        numbers = [str(int(v)) if i % 4 == 0 else str(round(v * 1000)) for i, v in enumerate(values)]
        parts.append(f"{fap}:{','.join(numbers)}")
    return hashlib.sha256(";".join(parts).encode()).hexdigest()


def mirror_landmarks() -> np.ndarray:
    """Index of each canonical landmark's mirror image (x -> -x)."""
    points = np.array(
        [[float(v) for v in line.split()[1:4]] for line in CANONICAL.read_text().splitlines() if line.startswith("v ")]
    )
    mirrored = points * np.array([-1.0, 1.0, 1.0])
    distances = np.linalg.norm(points[None, :, :] - mirrored[:, None, :], axis=2)  # (468, 468)
    return distances.argmin(axis=1)


def main() -> None:
    if not DATA.exists():
        raise SystemExit(f"{DATA} is missing: run `python -m speechface_training prepare` first")
    features, targets, clips = load("train")
    mean_f, mean_x = features.mean(0), targets.mean(0)
    centred_f, centred_x = features - mean_f, targets - mean_x
    gram = centred_f.T @ centred_f + RIDGE * len(features) * np.eye(len(MOUTH_FAPS))
    weights = np.linalg.solve(gram, centred_f.T @ centred_x).reshape(len(MOUTH_FAPS), LANDMARKS, 3)  # (K, 468, 3)

    mirror = mirror_landmarks()
    canonical_y = np.array(
        [float(line.split()[2]) for line in CANONICAL.read_text().splitlines() if line.startswith("v ")]
    )
    flip = np.array([-1.0, 1.0, 1.0])
    row = {fap: i for i, fap in enumerate(MOUTH_FAPS)}
    symmetric = np.zeros_like(weights)
    for fap in MOUTH_FAPS:
        if fap == 15:
            continue
        # The mirror FAP's field, mirrored: FAP 7 (+ = right corner to -x) mirrored is FAP 6 (+ = left corner to +x).
        partner = weights[row[MIRROR_FAP[fap]]][mirror] * flip
        symmetric[row[fap]] = 0.5 * (weights[row[fap]] + partner)

    val_f, val_x, val_clips = load("val")
    predicted = (val_f - mean_f) @ symmetric.reshape(len(MOUTH_FAPS), -1) + mean_x
    lips = sorted(
        {
            0,
            13,
            14,
            17,
            37,
            39,
            40,
            61,
            78,
            81,
            82,
            84,
            87,
            88,
            91,
            95,
            146,
            178,
            181,
            185,
            191,
            267,
            269,
            270,
            291,
            308,
            311,
            312,
            314,
            317,
            318,
            321,
            324,
            375,
            402,
            405,
            409,
            415,
        }
    )
    columns = np.array([3 * index + axis for index in lips for axis in range(3)])
    residual = ((val_x[:, columns] - predicted[:, columns]) ** 2).sum()
    total = ((val_x[:, columns] - val_x[:, columns].mean(0)) ** 2).sum()
    r2 = 1.0 - residual / total
    rms_mm = 10.0 * np.sqrt(residual / val_x[:, columns].size)

    entries = []
    fields: dict[int, list[float]] = {}
    for fap in FIELD_FAPS:
        field = symmetric[row[fap]]
        significant = (np.abs(field).max(axis=1) > KEEP_ABOVE) & (canonical_y < BELOW_Y_CM)
        values = []
        for index in np.nonzero(significant)[0]:
            values += [int(index), *[round(float(v), 3) for v in field[index]]]
        fields[fap] = values
        entries.append(f"  {fap}: [{', '.join(map(str, values))}],")
    provenance = {
        "data": f"GRID s1 (CC BY 4.0), speechface_training prepare, train split: {clips} clips, {len(features)} frames",
        "validation": f"val split, {val_clips} clips, {len(val_f)} frames",
        "lipLandmarkR2": round(float(r2), 4),
        "lipLandmarkRmsMm": round(float(rms_mm), 3),
        "ridgeCm2": RIDGE,
    }
    OUT.write_text(
        f"""// Generated by scripts/face/derive-fap-fields.py from tracked GRID s1 talking-face video. Do not edit.
// Mouth FAP displacement fields regressed from real landmark motion: for each FAP, the landmarks it moves, as
// [landmark, dx, dy, dz, ...] with d in cm per cm of the FAP's feature-point displacement (dimensionless; the face
// multiplies by its own FAPU0). Left/right symmetrised. Ridge regression on {len(MOUTH_FAPS)} mouth FAPs jointly.

export const DATA_FIELD_PROVENANCE = {json.dumps(provenance, indent=2)} as const;

export const DATA_FAP_FIELDS: Readonly<Record<number, readonly number[]>> = {{
{chr(10).join(entries)}
}};
"""
    )
    manifest = {
        "module": "src/face/dataFapFields.ts",
        "generatedBy": "scripts/face/derive-fap-fields.py",
        "inputs": "training/work/grid-s1/ (GRID s1 via speechface_training prepare; not in the repository)",
        "landmarksPerFap": {str(fap): len(values) // 4 for fap, values in fields.items()},
        "coefficientDigest": fields_digest(fields),
        "provenance": provenance,
    }
    MANIFEST.write_text(json.dumps(manifest, indent=2) + "\n")
    print(json.dumps(provenance, indent=2))
    fdp_of = {
        4: 13,
        5: 14,
        6: 308,
        7: 78,
        8: 311,
        9: 81,
        10: 402,
        11: 178,
        12: 308,
        13: 78,
        16: 14,
        17: 13,
        51: 0,
        52: 17,
    }
    for fap, landmark in fdp_of.items():
        print(
            f"FAP {fap}: field at its feature point (landmark {landmark}) =",
            np.round(symmetric[row[fap]][landmark], 3),
        )
    print(f"wrote {OUT.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
