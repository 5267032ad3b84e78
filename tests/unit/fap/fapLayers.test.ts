import { describe, expect, it } from 'vitest';
import {
  EXPRESSION_PRESETS,
  SpeechFaceError,
  FapLayers,
  IdleBehaviour,
  VISEME_PRESETS,
  addExpressionBlend,
  addVisemeBlend,
  constrainFaps,
  createFapMask,
  createFapValues,
} from './faceEntry.ts';

const CLOSED_LIPS = { innerGap: 0, upperCompression: 240, lowerCompression: 300 };

function speech(values: Record<number, number>): Float32Array {
  const faps = createFapValues();
  for (const [fap, value] of Object.entries(values)) faps[Number(fap)] = value;
  return faps;
}

describe('visemes and expressions (FAP 1 and 2)', () => {
  it('blends two visemes by viseme_blend: 63 is the first only, 0 the second only, 32 about half each', () => {
    const first = addVisemeBlend(createFapValues(), 10, 14, 63);
    expect(first[3]).toBeCloseTo(VISEME_PRESETS[10]![3]!, 4);
    const second = addVisemeBlend(createFapValues(), 10, 14, 0);
    expect(second[3]).toBeCloseTo(VISEME_PRESETS[14]![3]!, 4);
    const half = addVisemeBlend(createFapValues(), 10, 14, 32);
    expect(half[3]).toBeCloseTo((VISEME_PRESETS[10]![3]! * 32) / 63 + (VISEME_PRESETS[14]![3]! * 31) / 63, 3);
  });

  it('opens the jaw for the open vowel aa and rounds the lips for ou', () => {
    expect(VISEME_PRESETS[10]![3]!).toBeGreaterThan(VISEME_PRESETS[14]![3]!);
    expect(VISEME_PRESETS[14]![6]!).toBeLessThan(0); // corners move in
    expect(VISEME_PRESETS[14]![16]!).toBeGreaterThan(0); // lips push out
    expect(Object.keys(VISEME_PRESETS[0]!)).toHaveLength(0);
  });

  it('scales an expression by its intensity (0..63) and raises the lip corners for joy', () => {
    const joy = addExpressionBlend(createFapValues(), 'joy', 63);
    expect(joy[12]).toBeCloseTo(EXPRESSION_PRESETS.joy[12]!, 4);
    expect(joy[12]).toBeGreaterThan(0);
    expect(joy[13]).toBeCloseTo(joy[12]!, 4);
    const halfJoy = addExpressionBlend(createFapValues(), 1, 31.5);
    expect(halfJoy[12]).toBeCloseTo(joy[12]! / 2, 3);
  });

  it('rejects a viseme or expression that does not exist with a typed error', () => {
    const layers = new FapLayers({ idle: false });
    expect(() => layers.setViseme({ first: 15, second: 0, blend: 63 })).toThrow(SpeechFaceError);
    expect(() =>
      layers.setExpression({ first: 'smug' as 'joy', firstIntensity: 1, second: 'neutral', secondIntensity: 0 }, 0),
    ).toThrow(/UNKNOWN_VISEME_OR_EXPRESSION/);
  });
});

describe('FAP layers', () => {
  it('lets the speech FAPs its mask drives override the viseme preset, a driven 0 included', () => {
    const layers = new FapLayers({ idle: false });
    layers.setViseme({ first: 10, second: 0, blend: 63 });
    expect(layers.compose(0)[3]).toBeCloseTo(VISEME_PRESETS[10]![3]!, 3);
    const driven = createFapMask();
    driven[3] = 1;
    driven[4] = 1;
    layers.setSpeech({ values: speech({ 3: 100, 5: 999 }), driven });
    const out = layers.compose(0);
    expect(out[3]).toBe(100);
    expect(out[4]).toBe(0); // driven, and 0: a pose, not "absent"
    expect(out[5]).toBeCloseTo(VISEME_PRESETS[10]![5]!, 3); // not driven: the viseme shows, whatever the value
    layers.setSpeech(speech({ 3: 100 })); // a bare frame drives every FAP
    expect(layers.compose(0)[5]).toBe(0);
  });

  it('marks what each layer drives: speech by its mask, the viseme and expression by their presets, idle', () => {
    const layers = new FapLayers({ idle: { blinks: false, saccades: false, headMotion: true, seed: 1 } });
    const driven = createFapMask();
    driven[3] = 1;
    layers.setSpeech({ values: speech({ 3: 100 }), driven });
    layers.setViseme({ first: 1, second: 0, blend: 63 });
    layers.setExpression({ first: 'surprise', firstIntensity: 1, second: 'neutral', secondIntensity: 0 }, 0);
    layers.compose(0.1);
    const expected = new Set([3, 49, ...Object.keys(VISEME_PRESETS[1]!).map(Number)]);
    for (const fap of Object.keys(EXPRESSION_PRESETS.surprise).map(Number)) expected.add(fap);
    for (let fap = 1; fap <= 68; fap++)
      expect(layers.driven[fap], `FAP ${fap}`).toBe(expected.has(fap) || (fap >= 48 && fap <= 50) ? 1 : 0);
    expect(layers.driven[19]).toBe(expected.has(19) ? 1 : 0); // no blinks, no saccades: idle leaves the lids
  });

  it("keeps a smile's corners while speech drives the jaw, and drops the smile's own jaw opening", () => {
    const layers = new FapLayers({ idle: false });
    layers.setExpression({ first: 'joy', firstIntensity: 1, second: 'neutral', secondIntensity: 0 }, 0);
    const silent = Float32Array.from(layers.compose(0));
    expect(silent[3]).toBeCloseTo(EXPRESSION_PRESETS.joy[3]!, 3);
    layers.setSpeech(speech({ 3: 500, 5: -520 }));
    const talking = layers.compose(0);
    expect(talking[3]).toBe(500);
    expect(talking[12]).toBeCloseTo(EXPRESSION_PRESETS.joy[12]!, 3);
    expect(talking[41]).toBeCloseTo(EXPRESSION_PRESETS.joy[41]!, 3);
  });

  it('fades an expression in over its fade time, frame-rate independently', () => {
    const run = (step: number): number => {
      const layers = new FapLayers({ idle: false });
      layers.setExpression({ first: 'surprise', firstIntensity: 1, second: 'neutral', secondIntensity: 0 }, 0.4);
      let out = 0;
      for (let t = 0; t < 0.2 - 1e-9; t += step) out = layers.compose(step)[31]!;
      return out;
    };
    expect(run(0.01)).toBeCloseTo(EXPRESSION_PRESETS.surprise[31]! / 2, 1);
    expect(run(0.05)).toBeCloseTo(run(0.01), 1);
  });

  it('shuts the eyes fully at the peak of a blink, whatever the expression, and leaves the mouth to speech', () => {
    const layers = new FapLayers({ idle: { saccades: false, headMotion: false, seed: 3 } });
    layers.setExpression({ first: 'surprise', firstIntensity: 1, second: 'neutral', secondIntensity: 0 }, 0);
    layers.setSpeech(speech({ 3: 400, 5: -420 }));
    let peak: Float32Array | null = null;
    for (let step = 0; step < 4000 && !peak; step++) {
      const out = layers.compose(0.005);
      if (layers.idle!.blinkClosure === 1) peak = Float32Array.from(out);
      expect(out[3]).toBe(400);
    }
    expect(peak).not.toBeNull();
    constrainFaps(peak!, CLOSED_LIPS);
    expect(peak![19]! + peak![21]!).toBeCloseTo(1024, 3);
    expect(peak![20]! + peak![22]!).toBeCloseTo(1024, 3);
  });

  it('refuses frames that are not 69 FAP values', () => {
    const layers = new FapLayers({ idle: false });
    expect(() => layers.setSpeech(new Float32Array(10))).toThrow(/INVALID_FAP_VALUES/);
    expect(() => layers.compose(Number.NaN)).toThrow(SpeechFaceError);
  });
});

describe('idle behaviour', () => {
  it('blinks at natural intervals: between 8 and 30 blinks a minute, each under 0.4 s', () => {
    const idle = new IdleBehaviour({ seed: 11 });
    let blinks = 0;
    let closedFor = 0;
    let longest = 0;
    let wasClosing = false;
    for (let t = 0; t < 60; t += 0.01) {
      idle.update(0.01);
      const closing = idle.blinkClosure > 0;
      if (closing && !wasClosing) blinks++;
      closedFor = closing ? closedFor + 0.01 : 0;
      longest = Math.max(longest, closedFor);
      wasClosing = closing;
    }
    expect(blinks).toBeGreaterThanOrEqual(8);
    expect(blinks).toBeLessThanOrEqual(30);
    expect(longest).toBeLessThan(0.4);
  });

  it('keeps gaze and head motion small and is the same for the same seed', () => {
    const a = new IdleBehaviour({ seed: 5 });
    const b = new IdleBehaviour({ seed: 5 });
    let maxYaw = 0;
    let maxHead = 0;
    for (let t = 0; t < 30; t += 1 / 60) {
      a.update(1 / 60);
      b.update(1 / 60);
      expect(Array.from(a.values)).toEqual(Array.from(b.values));
      maxYaw = Math.max(maxYaw, Math.abs(a.values[23]!));
      maxHead = Math.max(maxHead, Math.abs(a.values[49]!));
      for (let fap = 3; fap <= 18; fap++) expect(a.values[fap]).toBe(0);
    }
    expect(maxYaw).toBeGreaterThan(1000);
    expect(maxYaw).toBeLessThanOrEqual(9000);
    expect(maxHead).toBeLessThanOrEqual(2600);
  });

  it('validates its options', () => {
    expect(() => new IdleBehaviour({ seed: 1.5 })).toThrow(/idle.seed/);
    expect(() => new IdleBehaviour({ blinks: 'yes' as unknown as boolean })).toThrow(/idle.blinks/);
    expect(() => new IdleBehaviour({ meanBlinkIntervalSeconds: 0.1 })).toThrow(/meanBlinkIntervalSeconds/);
  });
});

describe('FAP limits', () => {
  it('clamps to the stated limits, zeroes non-finite values and keeps the lips and lids from crossing', () => {
    const values = speech({ 3: 5000, 4: 300, 5: 200, 19: 900, 21: 500, 41: -50, 49: Number.NaN });
    constrainFaps(values, { ...CLOSED_LIPS, innerGap: 100 });
    expect(values[3]).toBe(1100);
    expect(values[4]! + values[5]!).toBeCloseTo(100, 3); // the lips meet
    expect(values[4]! / values[5]!).toBeCloseTo(1.5, 3); // each side gave up in proportion to its push
    expect(values[19]! + values[21]!).toBeCloseTo(1024, 3);
    expect(values[41]).toBe(0);
    expect(values[49]).toBe(0);
  });
});
