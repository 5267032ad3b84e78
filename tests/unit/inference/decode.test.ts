import { describe, expect, it } from 'vitest';
import { createFapValues } from '../../../src/fap/fapFrame.ts';
import { createDecoder, decodePatternIndex } from '../../../src/inference/decode.ts';

describe('decoding', () => {
  it('reads the bits most significant first, 1 at >= 0.5', () => {
    expect(decodePatternIndex(Float32Array.from([1, 0, 0.5, 0.49, 0.51]), 5, 32)).toBe(0b10101);
    expect(decodePatternIndex(Float32Array.from([0, 0, 0, 0, 0]), 5, 32)).toBe(0);
  });

  it('clamps a code past the pattern book to its last pattern', () => {
    expect(decodePatternIndex(Float32Array.from([1, 1, 1, 1, 1]), 5, 29)).toBe(28);
  });

  it('writes a pattern centroid into the FAPs it names', () => {
    const decoder = createDecoder({ kind: 'binary_pattern', bits: 2 }, [3, 5], {
      faps: [3, 5],
      centroids: [Float32Array.from([1, 2]), Float32Array.from([30, 50]), Float32Array.from([300, 500])],
    });
    const values = createFapValues();
    decoder.decode(Float32Array.from([0.9, 0.1]), values); // code 2
    expect([values[3], values[4], values[5]]).toEqual([300, 0, 500]);
  });

  it('writes direct outputs to their FAP numbers in order', () => {
    const decoder = createDecoder({ kind: 'direct' }, [51, 3]);
    const values = createFapValues();
    decoder.decode(Float32Array.from([-12.5, 40]), values);
    expect([values[51], values[3]]).toEqual([-12.5, 40]);
  });
});
