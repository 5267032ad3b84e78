// The generated data-derived lip fields (src/face/dataFapFields.ts) cannot be rebuilt from the repository alone:
// their input, GRID s1 prepared by speechface_training, lives outside it. So the shipped module is checked against
// the manifest scripts/face/derive-fap-fields.py writes beside it: shape, a digest of every coefficient, the fit.
import { createHash } from 'node:crypto';
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { DATA_FAP_FIELDS, DATA_FIELD_PROVENANCE } from '../../../src/face/dataFapFields.ts';

interface Manifest {
  landmarksPerFap: Record<string, number>;
  coefficientDigest: string;
  provenance: Record<string, unknown>;
}

const manifest = JSON.parse(
  readFileSync(new URL('../../../scripts/face/data-fap-fields.manifest.json', import.meta.url), 'utf8'),
) as Manifest;

/** The script's `fields_digest`: `fap:landmark,dx,dy,dz,...;...`, d in integer thousandths, sha256. */
function fieldsDigest(fields: Readonly<Record<number, readonly number[]>>): string {
  const canonical = Object.keys(fields)
    .map(Number)
    .sort((a, b) => a - b)
    .map((fap) => `${fap}:${fields[fap]!.map((v, i) => (i % 4 === 0 ? v : Math.round(v * 1000))).join(',')}`)
    .join(';');
  return createHash('sha256').update(canonical).digest('hex');
}

describe('the shipped data-derived lip fields', () => {
  it('have the shape the manifest records: [landmark, dx, dy, dz] rows of face landmarks (0-467), per FAP', () => {
    const perFap = Object.fromEntries(
      Object.entries(DATA_FAP_FIELDS).map(([fap, flat]) => {
        expect(flat.length % 4, `FAP ${fap}`).toBe(0);
        for (let i = 0; i < flat.length; i += 4) {
          expect(Number.isInteger(flat[i]) && flat[i]! >= 0 && flat[i]! < 468, `FAP ${fap} row ${i / 4}`).toBe(true);
        }
        return [fap, flat.length / 4];
      }),
    );
    expect(perFap).toEqual(manifest.landmarksPerFap);
  });

  it('hold exactly the coefficients and fit figures the script recorded', () => {
    expect(fieldsDigest(DATA_FAP_FIELDS)).toBe(manifest.coefficientDigest);
    expect(DATA_FIELD_PROVENANCE).toEqual(manifest.provenance);
  });
});
