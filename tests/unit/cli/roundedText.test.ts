// The CSV's number text (formatFrames.ts `roundedText`) is the text of the rounded number it replaces.
import { describe, expect, it } from 'vitest';
import { round, roundedText } from '../../../src/cli/formatFrames.ts';

describe('roundedText', () => {
  it('gives String(round(value, digits)) for random values of every magnitude a track has, and past them', () => {
    let seed = 7;
    const random = () => ((seed = (seed * 1103515245 + 12345) % 2 ** 31) / 2 ** 31) * 2 - 1;
    for (let i = 0; i < 20000; i++) {
      const value = random() * 10 ** Math.floor(random() * 14);
      for (const digits of [4, 6]) expect(roundedText(value, digits)).toBe(String(round(value, digits)));
    }
  });

  it('gives the rounded text at the edges: zeros, negative zero, halves, whole numbers, NaN, ±∞, 1e21', () => {
    const values = [0, -0, -0.00001, 0.00005, -0.00005, 0.12345, 2.5, 12, -12, 100, 1e-7, 99999.99995, 1e10, 1e21];
    for (const value of [...values, NaN, Infinity, -Infinity, 123456789012.3456])
      for (const digits of [0, 4, 6]) expect(roundedText(value, digits)).toBe(String(round(value, digits)));
    expect(roundedText(-0.00001, 4)).toBe('0');
    expect(roundedText(12.5, 4)).toBe('12.5');
  });
});
