import { describe, expect, it } from 'vitest';
import { createElementTts } from '../../../src/element/ttsQueue.ts';
import type { PushSource } from '../../../src/sources/pushSource.ts';

/** A push source that records what it is asked. */
function recordingSource(calls: string[]): PushSource {
  return {
    kind: 'push',
    append: async (samples, sampleRateHz) => void calls.push(`append ${samples.length}@${sampleRateHz}`),
    flush: async () => void calls.push('flush'),
    interrupt: () => void calls.push('interrupt'),
    queuedSeconds: 0.5,
  };
}

describe('el.tts', () => {
  it('connects a push source at the first append and feeds it', async () => {
    const calls: string[] = [];
    let connected: PushSource | undefined;
    const tts = createElementTts(
      async () => {
        if (!connected) calls.push('connect');
        connected ??= recordingSource(calls);
        return connected;
      },
      () => connected,
    );
    await tts.append(new Float32Array(160), 16000);
    await tts.append(new Float32Array(80), 16000);
    await tts.flush();
    tts.interrupt();
    expect(calls).toEqual(['connect', 'append 160@16000', 'append 80@16000', 'flush', 'interrupt']);
    expect(tts.queuedSeconds).toBe(0.5);
  });

  it('does nothing on flush or interrupt before any append', async () => {
    const tts = createElementTts(
      () => Promise.reject(new Error('must not connect')),
      () => undefined,
    );
    await tts.flush();
    tts.interrupt();
    expect(tts.queuedSeconds).toBe(0);
  });
});
