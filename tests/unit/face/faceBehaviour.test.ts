// One behaviour suite for every face: the default MPEG-4 head, an avatar binding, and a FaceDriver with a target
// written against the exported FaceTarget interface. They share one core, so they must behave alike; what only
// one of them does is tested in its own file.
import { describe, expect, it } from 'vitest';
import {
  ARKIT_BLENDSHAPES,
  AvatarBinding,
  EXPRESSION_PRESETS,
  FAP_LIMITS,
  FaceDriver,
  Mpeg4Face,
  VISEME_PRESETS,
  addVisemeBlend,
  createFapMask,
  createFapValues,
  isSpeechFaceError,
  type ComposedFaps,
  type FaceDriverOptions,
  type FaceTarget,
} from '../fap/faceEntry.ts';
import { loadTestAvatar } from '../retarget/avatarFixture.ts';

/** What every face offers (Mpeg4Face forwards to its FaceDriver; AvatarBinding is one). */
type Face = Pick<
  FaceDriver,
  | 'applyFaps'
  | 'setViseme'
  | 'setVisemeBlend'
  | 'setExpression'
  | 'setExpressionBlend'
  | 'update'
  | 'faps'
  | 'driven'
  | 'dispose'
>;

/** A user's target: keeps a copy of each frame it is shown. */
class RecordingTarget implements FaceTarget {
  readonly shown: Float32Array[] = [];
  disposed = 0;
  apply(frame: ComposedFaps): void {
    this.shown.push(Float32Array.from(frame.values));
  }
  dispose(): void {
    this.disposed++;
  }
}

const FACES: readonly { name: string; create: (options?: FaceDriverOptions) => Promise<Face> }[] = [
  { name: 'Mpeg4Face', create: (options) => Mpeg4Face.create(options) },
  {
    name: 'AvatarBinding (ARKit avatar)',
    create: async (options) => AvatarBinding.fromObject(await loadTestAvatar(ARKIT_BLENDSHAPES), options),
  },
  {
    name: 'FaceDriver with a custom target',
    create: async (options) => new FaceDriver(new RecordingTarget(), options),
  },
];

function frame(values: Record<number, number>): Float32Array {
  const faps = createFapValues();
  for (const [fap, value] of Object.entries(values)) faps[Number(fap)] = value;
  return faps;
}

function drives(faps: readonly number[]): Uint8Array {
  const mask = createFapMask();
  for (const fap of faps) mask[fap] = 1;
  return mask;
}

async function rejection(promise: Promise<unknown>): Promise<unknown> {
  return promise.then(
    () => undefined,
    (error: unknown) => error,
  );
}

describe.each(FACES)('$name', ({ create }) => {
  it('shows a viseme (FAP 1) by name or number, scaled by its intensity, and a blend of two', async () => {
    const face = await create({ idle: false });
    face.setViseme('aa');
    face.update(0);
    expect(face.faps[3]).toBeCloseTo(VISEME_PRESETS[10]![3]!, 3);
    face.setViseme(10, 0.5);
    face.update(0);
    expect(face.faps[3]).toBeCloseTo(VISEME_PRESETS[10]![3]! / 2, 1);
    face.setVisemeBlend('aa', 'ou', 32);
    face.update(0);
    expect(face.faps[3]).toBeCloseTo(addVisemeBlend(createFapValues(), 10, 14, 32)[3]!, 3);
    face.setViseme(null);
    face.update(0);
    expect(face.faps[3]).toBe(0);
    face.dispose();
  });

  it('shows a viseme where the speech frame does not drive, and speech where it does (a driven 0 included)', async () => {
    const face = await create({ idle: false });
    face.setViseme('aa');
    face.applyFaps({ values: frame({ 3: 1e-40, 5: 0 }), driven: drives([5]) }); // FAP 3's tiny value is not driven
    face.update(0);
    expect(face.faps[3]).toBeCloseTo(VISEME_PRESETS[10]![3]!, 3);
    expect(face.faps[5]).toBe(0);
    face.applyFaps(frame({ 3: 200 })); // a bare frame drives every FAP
    face.update(0);
    expect(face.faps[3]).toBe(200);
    expect(face.faps[5]).toBe(0);
    face.dispose();
  });

  it('fades an expression (FAP 2) in, by name or number, and blends two', async () => {
    const face = await create({ idle: false });
    face.setExpression('surprise', 1, 0.4);
    face.update(0.2);
    expect(face.faps[31]).toBeCloseTo(EXPRESSION_PRESETS.surprise[31]! / 2, 0);
    face.update(0.2);
    expect(face.faps[31]).toBeCloseTo(EXPRESSION_PRESETS.surprise[31]!, 3);
    face.setExpression(1, 1, 0); // 1 = joy
    face.update(0);
    expect(face.faps[12]).toBeCloseTo(EXPRESSION_PRESETS.joy[12]!, 3);
    face.setExpressionBlend('joy', 0.5, 'surprise', 0.5, 0);
    face.update(0);
    expect(face.faps[31]).toBeCloseTo(EXPRESSION_PRESETS.surprise[31]! / 2 + (EXPRESSION_PRESETS.joy[31] ?? 0) / 2, 3);
    face.dispose();
  });

  it('lives on its own with idle on (blinks, head drift) and never moves the mouth; stays still with idle off', async () => {
    const living = await create({ idle: { seed: 4 } });
    const still = await create({ idle: false });
    let blinked = false;
    let headMoved = false;
    for (let t = 0; t < 60; t += 1 / 30) {
      living.update(1 / 30);
      still.update(1 / 30);
      blinked ||= living.faps[19]! > 900;
      headMoved ||= Math.abs(living.faps[49]!) > 500;
      for (const fap of [3, 4, 5, 51, 52]) expect(living.faps[fap]).toBe(0);
    }
    expect(blinked).toBe(true);
    expect(headMoved).toBe(true);
    expect(Array.from(still.faps).every((value) => value === 0)).toBe(true);
    living.dispose();
    still.dispose();
  });

  it('couples an undriven outer lip to its driven inner partner (FAP n + 47 follows n), unless lipCoupling is none', async () => {
    const coupled = await create({ idle: false });
    const plain = await create({ idle: false, lipCoupling: 'none' });
    const speech = { values: frame({ 4: -200, 12: 150, 52: -60 }), driven: drives([4, 12, 52, 5]) };
    for (const face of [coupled, plain]) {
      face.applyFaps(speech);
      face.update(0);
    }
    expect(coupled.faps[51]).toBe(-200);
    expect(coupled.faps[59]).toBe(150);
    expect(coupled.faps[52]).toBe(-60); // driven itself: kept
    expect(coupled.driven[51]).toBe(1);
    expect(plain.faps[51]).toBe(0);
    expect(plain.driven[51]).toBe(0);
    coupled.dispose();
    plain.dispose();
  });

  it('clamps to FAP_LIMITS, shows a non-finite value as 0 and keeps the lips from crossing', async () => {
    const face = await create({ idle: false });
    face.applyFaps(frame({ 3: 1e9, 19: Number.NaN, 4: 600, 5: 600 }));
    face.update(1 / 60);
    expect(face.faps[3]).toBe(FAP_LIMITS[3]![1]);
    expect(face.faps[19]).toBe(0);
    expect(face.faps[4]! + face.faps[5]!).toBeLessThanOrEqual(1e-3); // MPEG-4 neutral lips touch: no gap to cross
    face.dispose();
  });

  it('refuses bad options, intensities, names and frames with typed errors that name the problem', async () => {
    for (const [options, message] of [
      [{ lipCoupling: 'sometimes' }, /lipCoupling/],
      [{ idle: { seed: 0.5 } }, /idle.seed/],
      [null, /options must be an object/],
    ] as const) {
      const error = await rejection(create(options as FaceDriverOptions));
      expect(isSpeechFaceError(error, 'INVALID_FACE_OPTIONS'), String(error)).toBe(true);
      expect(String(error)).toMatch(message);
    }
    const face = await create({ idle: false });
    const code = (act: () => void): string | undefined => {
      try {
        act();
      } catch (error) {
        return isSpeechFaceError(error) ? error.code : String(error);
      }
      return undefined;
    };
    expect(code(() => face.setViseme('aa', 1.5))).toBe('INVALID_FACE_OPTIONS'); // no silent clamping
    expect(code(() => face.setViseme('aa', Number.NaN))).toBe('INVALID_FACE_OPTIONS');
    expect(code(() => face.setVisemeBlend('aa', 'ou', 64))).toBe('INVALID_FACE_OPTIONS');
    expect(code(() => face.setViseme('zz' as 'aa'))).toBe('UNKNOWN_VISEME_OR_EXPRESSION');
    expect(code(() => face.setViseme(15))).toBe('UNKNOWN_VISEME_OR_EXPRESSION');
    expect(code(() => face.setExpression('smug' as 'joy'))).toBe('UNKNOWN_VISEME_OR_EXPRESSION');
    expect(code(() => face.setExpression(7))).toBe('UNKNOWN_VISEME_OR_EXPRESSION');
    expect(code(() => face.setExpression('joy', 2))).toBe('INVALID_FACE_OPTIONS');
    expect(code(() => face.setExpression('joy', 1, -1))).toBe('INVALID_FACE_OPTIONS');
    expect(code(() => face.applyFaps(new Float32Array(3)))).toBe('INVALID_FAP_VALUES');
    expect(code(() => face.applyFaps({ values: createFapValues(), driven: new Uint8Array(3) }))).toBe(
      'INVALID_FAP_VALUES',
    );
    expect(code(() => face.update(Number.NaN))).toBe('INVALID_FACE_OPTIONS');
    face.dispose();
  });

  it('refuses to be used after dispose, and a second dispose does nothing', async () => {
    const face = await create({ idle: false });
    face.dispose();
    face.dispose();
    for (const act of [() => face.update(0), () => face.applyFaps(createFapValues()), () => face.setViseme('aa')]) {
      expect(act).toThrow(/FACE_DISPOSED/);
    }
  });
});

describe('a FaceTarget of your own', () => {
  it('is shown every update the composed, limited frame, and released once on dispose', () => {
    const target = new RecordingTarget();
    const driver = new FaceDriver(target, { idle: false });
    driver.applyFaps(frame({ 3: 5000 }));
    driver.update(0);
    driver.update(0);
    expect(target.shown).toHaveLength(2);
    expect(target.shown[1]![3]).toBe(FAP_LIMITS[3]![1]);
    driver.dispose();
    driver.dispose();
    expect(target.disposed).toBe(1);
  });
});
