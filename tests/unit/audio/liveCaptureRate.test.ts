// Live capture refuses an AudioContext whose rate the capture worklet cannot resample from, before it loads the
// worklet: a typed error for the caller instead of a processor that fails silently on the audio thread.
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { isSpeechFaceError } from '../../../src/errors.ts';
import { loadModel } from '../../../src/inference/loadModel.ts';
import type { SourceWiring } from '../../../src/sources/connection.ts';
import { LiveCapture } from '../../../src/sources/liveCapture.ts';

describe('live capture at the context rate', () => {
  for (const rateHz of [3000, 192000, 384000, 44100.5]) {
    it(`refuses a ${rateHz} Hz AudioContext with UNSUPPORTED_SAMPLE_RATE, loading nothing`, async () => {
      const sidecar = new URL('../../fixtures/models/random-default.json', import.meta.url);
      const model = await loadModel({
        sidecar: JSON.parse(readFileSync(sidecar, 'utf8')),
        onnx: new Uint8Array(readFileSync(new URL('random-default.onnx', sidecar))),
      });
      let loaded = false;
      const context = {
        sampleRate: rateHz,
        audioWorklet: { addModule: async () => void (loaded = true) },
      } as unknown as AudioContext;
      const wiring = { context, model, workletUrl: 'capture.js', loadTimeoutSeconds: 1 } as unknown as SourceWiring;
      const error = await LiveCapture.start({} as AudioNode, wiring).catch((caught: unknown) => caught);
      expect(isSpeechFaceError(error, 'UNSUPPORTED_SAMPLE_RATE')).toBe(true);
      expect((error as Error).message).toMatch(`the AudioContext sample rate ${rateHz} Hz is not supported`);
      expect(loaded).toBe(false);
      await model.dispose();
    });
  }
});
