import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { SPEECHFACE_ERROR_FIXES, SpeechFaceError, isSpeechFaceError } from '../../../src/errors.ts';

/** The codes in one tuple of training/speechface_training/features/errors.py, e.g. `SHARED_FEATURE_ERROR_CODES`. */
function pythonCodes(tupleName: string): string[] {
  const source = readFileSync(
    new URL('../../../training/speechface_training/features/errors.py', import.meta.url),
    'utf8',
  );
  const tuple = new RegExp(`^${tupleName} = \\(([^)]*)\\)`, 'm').exec(source);
  if (!tuple) throw new Error(`errors.py has no tuple ${tupleName}`);
  return [...tuple[1]!.matchAll(/"([A-Z_]+)"/g)].map((match) => match[1]!);
}

describe('SpeechFaceError codes', () => {
  it('are SCREAMING_SNAKE and each has a fix', () => {
    for (const [code, fix] of Object.entries(SPEECHFACE_ERROR_FIXES)) {
      expect(code).toMatch(/^[A-Z]+(_[A-Z0-9]+)*$/);
      expect(fix.length).toBeGreaterThan(10);
    }
  });

  it('include every feature code the Python reference shares, and none of its training-only codes', () => {
    const shared = pythonCodes('SHARED_FEATURE_ERROR_CODES');
    expect(shared.length).toBeGreaterThanOrEqual(7);
    for (const code of shared) expect(Object.keys(SPEECHFACE_ERROR_FIXES)).toContain(code);
    for (const code of pythonCodes('TRAINING_ONLY_ERROR_CODES'))
      expect(Object.keys(SPEECHFACE_ERROR_FIXES)).not.toContain(code);
  });

  it('make messages "CODE: problem. Fix: fix." that isSpeechFaceError narrows by code', () => {
    const error = new SpeechFaceError('NON_FINITE_SAMPLES', 'sample 3 is NaN');
    expect(error.message).toBe(
      `NON_FINITE_SAMPLES: sample 3 is NaN. Fix: ${SPEECHFACE_ERROR_FIXES.NON_FINITE_SAMPLES}.`,
    );
    expect(error.name).toBe('SpeechFaceError');
    expect(isSpeechFaceError(error, 'NON_FINITE_SAMPLES')).toBe(true);
    expect(isSpeechFaceError(error, 'INVALID_OPTIONS')).toBe(false);
    expect(isSpeechFaceError(new Error('NON_FINITE_SAMPLES: x'))).toBe(false);
  });
});
