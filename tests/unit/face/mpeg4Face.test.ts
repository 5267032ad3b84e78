// What only the default face does; the behaviour it shares with every face is in faceBehaviour.test.ts.
import { readFileSync } from 'node:fs';
import { Mesh } from 'three';
import { describe, expect, it } from 'vitest';
import { Mpeg4Face, isSpeechFaceError } from '../fap/faceEntry.ts';

describe('Mpeg4Face', () => {
  it('rejects a bad fields option with a typed error that names it, before building anything', async () => {
    const error = await Mpeg4Face.create({ fields: 'learned' as 'data' }).catch((caught: unknown) => caught);
    expect(isSpeechFaceError(error, 'INVALID_FACE_OPTIONS')).toBe(true);
    expect(String(error)).toMatch(/fields must be one of 'hand', 'data'/);
  });

  it('gives FAPU0 in metres (the Object3D) beside the rig in cm', async () => {
    const face = await Mpeg4Face.create({ idle: false });
    for (const unit of ['IRISD0', 'ES0', 'ENS0', 'MNS0', 'MW0'] as const) {
      expect(face.fapuMetres[unit]).toBeCloseTo(face.rig.fapuCm[unit] / 100, 9);
    }
    expect(face.fapuMetres.MW0).toBeGreaterThan(0.03); // a mouth a few cm wide
    expect(face.fapuMetres.MW0).toBeLessThan(0.08);
    face.dispose();
  });

  it("fires three.js's 'dispose' event once, frees its geometries and leaves its parent", async () => {
    const face = await Mpeg4Face.create({ idle: false });
    const parent = new Mesh();
    parent.add(face);
    let events = 0;
    face.addEventListener('dispose', () => events++);
    let geometriesFreed = 0;
    face.rig.mesh.geometry.addEventListener('dispose', () => geometriesFreed++);
    face.dispose();
    face.dispose();
    expect(events).toBe(1);
    expect(geometriesFreed).toBe(1);
    expect(face.parent).toBeNull();
  });

  it("loads the data-derived lip fields only for fields: 'data' (a module apart from the face's code)", () => {
    const imports = (file: string): string[] =>
      [
        ...readFileSync(new URL(`../../../src/face/${file}`, import.meta.url), 'utf8').matchAll(
          /^import .* from '(.*)';$/gm,
        ),
      ].map((match) => match[1]!);
    // No static import of the generated module anywhere in the face: only loadDataFapFields' dynamic import.
    for (const file of ['Mpeg4Face.ts', 'faceRig.ts', 'fapFields.ts', 'index.ts']) {
      expect(imports(file), file).not.toContain('./dataFapFields.ts');
    }
    const source = readFileSync(new URL('../../../src/face/fapFields.ts', import.meta.url), 'utf8');
    expect(source).toContain("await import('./dataFapFields.ts')");
  });
});
