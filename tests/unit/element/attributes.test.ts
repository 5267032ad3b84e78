import { describe, expect, it } from 'vitest';
import { isSpeechFaceError } from '../../../src/errors.ts';
import {
  DEFAULT_LABEL,
  labelOf,
  parseExpressionAttribute,
  parseIdleAttribute,
  parseUrlAttribute,
  withRuntimeUrlAttributes,
} from '../../../src/element/attributes.ts';
import { thrown } from '../thrown.ts';

describe('<speech-face> attributes', () => {
  it('keeps idle life on unless the idle attribute says off', () => {
    expect([null, '', 'on', 'TRUE', ' yes '].map(parseIdleAttribute)).toEqual([true, true, true, true, true]);
    expect(['off', 'false', 'No', 'none'].map(parseIdleAttribute)).toEqual([false, false, false, false]);
  });

  it('rejects an idle value it cannot read with INVALID_OPTIONS naming it', () => {
    const error = thrown(() => parseIdleAttribute('sometimes'));
    expect(isSpeechFaceError(error, 'INVALID_OPTIONS')).toBe(true);
    expect((error as Error).message).toContain('idle="sometimes"');
  });

  it('reads an expression with an optional intensity', () => {
    expect(parseExpressionAttribute('joy')).toEqual({ name: 'joy', intensity: 1 });
    expect(parseExpressionAttribute(' Surprise  0.4 ')).toEqual({ name: 'surprise', intensity: 0.4 });
    expect(parseExpressionAttribute(null)).toBeNull();
    expect(parseExpressionAttribute('  ')).toBeNull();
  });

  it('names the known expressions when given an unknown one', () => {
    const error = thrown(() => parseExpressionAttribute('smug'));
    expect(isSpeechFaceError(error, 'UNKNOWN_VISEME_OR_EXPRESSION')).toBe(true);
    expect((error as Error).message).toContain('joy, sadness');
  });

  it('rejects an intensity outside 0-1 or extra words', () => {
    for (const value of ['joy 2', 'joy -0.1', 'joy loud', 'joy 0.5 0.5'])
      expect(
        isSpeechFaceError(
          thrown(() => parseExpressionAttribute(value)),
          'INVALID_OPTIONS',
        ),
      ).toBe(true);
  });

  it('reads a blank URL attribute as absent', () => {
    expect(parseUrlAttribute(null)).toBeUndefined();
    expect(parseUrlAttribute('   ')).toBeUndefined();
    expect(parseUrlAttribute(' /models/paper.json ')).toBe('/models/paper.json');
  });

  it('labels the face by default and by the label attribute', () => {
    expect(labelOf(null)).toBe(DEFAULT_LABEL);
    expect(labelOf(' ')).toBe(DEFAULT_LABEL);
    expect(labelOf('Ada, our guide')).toBe('Ada, our guide');
  });

  it("sets onnxRuntimeUrl from the onnx-runtime-url attribute, over configure()'s, keeping the other options", () => {
    const attributes: Record<string, string> = { 'onnx-runtime-url': ' /vendor/ort.wasm.bundle.min.mjs ' };
    const options = withRuntimeUrlAttributes(
      { onnxRuntimeUrl: '/configured/ort.mjs', numThreads: 2 },
      (name) => attributes[name] ?? null,
    );
    expect(options).toEqual({ onnxRuntimeUrl: '/vendor/ort.wasm.bundle.min.mjs', numThreads: 2 });
  });

  it("leaves configure()'s onnxRuntimeUrl where the onnx-runtime-url attribute is absent or blank", () => {
    for (const value of [null, '  '])
      expect(withRuntimeUrlAttributes({ onnxRuntimeUrl: '/configured/ort.mjs' }, () => value)).toEqual({
        onnxRuntimeUrl: '/configured/ort.mjs',
      });
  });
});
