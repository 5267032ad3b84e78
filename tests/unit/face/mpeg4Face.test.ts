import { describe, expect, it } from 'vitest';
import { SpeechFaceError, Mpeg4Face, createFapValues } from '../../../src/index.ts';

describe('Mpeg4Face', () => {
  it('rejects bad options with a typed error that names the option', async () => {
    await expect(Mpeg4Face.create({ lipCoupling: 'sometimes' as 'auto' })).rejects.toThrow(/lipCoupling/);
    await expect(Mpeg4Face.create({ fields: 'learned' as 'data' })).rejects.toThrow(SpeechFaceError);
    await expect(Mpeg4Face.create({ idle: { seed: 0.5 } })).rejects.toThrow(/idle.seed/);
  });

  it('copies inner-lip FAPs onto the outer lip when the outer ones are 0, unless lipCoupling is none', async () => {
    const coupled = await Mpeg4Face.create({ idle: false });
    const values = createFapValues();
    values[4] = -200;
    values[12] = 150;
    coupled.applyFaps(values);
    coupled.update(0);
    expect(coupled.faps[51]).toBe(-200);
    expect(coupled.faps[59]).toBe(150);
    values[51] = -50;
    coupled.applyFaps(values);
    coupled.update(0);
    expect(coupled.faps[51]).toBe(-50); // a value given for the outer lip is kept
    coupled.dispose();
    const plain = await Mpeg4Face.create({ idle: false, lipCoupling: 'none' });
    values[51] = 0;
    plain.applyFaps(values);
    plain.update(0);
    expect(plain.faps[51]).toBe(0);
    plain.dispose();
  });

  it('clamps what it applies and refuses to be used after dispose', async () => {
    const face = await Mpeg4Face.create({ idle: false });
    const values = createFapValues();
    values[3] = 1e9;
    values[19] = Number.NaN;
    face.applyFaps(values);
    face.update(1 / 60);
    expect(face.faps[3]).toBe(1100);
    expect(face.faps[19]).toBe(0);
    expect(() => face.applyFaps(new Float32Array(3))).toThrow(/INVALID_FAP_VALUES/);
    face.dispose();
    expect(() => face.update(0)).toThrow(/FACE_DISPOSED/);
  });

  it('lives on its own with idle on: the head drifts and the eyes blink within a minute', async () => {
    const face = await Mpeg4Face.create({ idle: { seed: 4 } });
    let blinked = false;
    let headMoved = false;
    for (let t = 0; t < 60; t += 1 / 30) {
      face.update(1 / 30);
      if (face.faps[19]! > 900) blinked = true;
      if (Math.abs(face.faps[49]!) > 500) headMoved = true;
      for (const fap of [3, 4, 5, 51, 52]) expect(face.faps[fap]).toBe(0); // idle never touches the mouth
    }
    expect(blinked).toBe(true);
    expect(headMoved).toBe(true);
    face.dispose();
  });
});
