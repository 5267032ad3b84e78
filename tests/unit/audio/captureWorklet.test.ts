// The capture worklet's processor, run in Node inside a minimal AudioWorkletGlobalScope: what it posts must be the
// offline resampler's output, in the chunks of its plan, on a continuous sample clock.
import { beforeAll, describe, expect, it } from 'vitest';
import type { CaptureMessage, CaptureProcessorOptions } from '../../../src/audio/captureProtocol.ts';
import { resample } from '../../../src/audio/resample/resample.ts';

interface FakePort {
  onmessage: ((event: { data: unknown }) => void) | null;
  postMessage(message: unknown, transfer?: unknown[]): void;
}
interface Processor {
  port: FakePort;
  process(inputs: Float32Array[][]): boolean;
}
type ProcessorClass = new (options: { processorOptions: CaptureProcessorOptions }) => Processor;

const CONTEXT_RATE_HZ = 48000;
const scope = globalThis as unknown as Record<string, unknown>;
let Capture: ProcessorClass;

beforeAll(async () => {
  scope.sampleRate = CONTEXT_RATE_HZ;
  scope.currentTime = 12.5;
  scope.AudioWorkletProcessor = class {
    readonly port: FakePort = { onmessage: null, postMessage: () => undefined };
  };
  scope.registerProcessor = (_name: string, processor: ProcessorClass) => (Capture = processor);
  await import('../../../src/audio/captureWorklet.ts');
});

/** Fixed 160-sample chunks (10 ms at 16 kHz). */
const EVERY_160: Pick<CaptureProcessorOptions, 'chunkSamples' | 'repeatFrom'> = { chunkSamples: [160], repeatFrom: 0 };

/**
 * Runs `signal` through a processor in 128-frame blocks (as stereo when `stereo`); each message is received as a
 * port delivers it, a structured clone taken when it is posted.
 */
function capture(
  signal: Float32Array,
  options: {
    stereo?: boolean;
    gapBlocks?: number[];
    plan?: Pick<CaptureProcessorOptions, 'chunkSamples' | 'repeatFrom'>;
  } = {},
) {
  const processor = new Capture({ processorOptions: { targetRateHz: 16000, ...(options.plan ?? EVERY_160) } });
  const messages: CaptureMessage[] = [];
  processor.port.postMessage = (message) => messages.push(structuredClone(message) as CaptureMessage);
  for (let block = 0, start = 0; start + 128 <= signal.length; block += 1) {
    if (options.gapBlocks?.includes(block)) {
      processor.process([[]]); // no input this block
      continue;
    }
    const mono = signal.subarray(start, start + 128);
    processor.process([options.stereo ? [mono, mono] : [mono]]);
    start += 128;
  }
  return messages;
}

const signal = Float32Array.from({ length: 48000 }, (_, i) => 0.5 * Math.sin((2 * Math.PI * 440 * i) / 48000));

describe('the capture worklet', () => {
  it('posts the offline resampler output, in 160-sample chunks on a continuous clock', () => {
    const messages = capture(signal);
    const offline = resample(signal, 48000, 16000);
    expect(messages.every((m) => m.kind === 'audio' && m.samples.length === 160)).toBe(true);
    messages.forEach((message, k) => {
      expect(message.firstSample).toBe(k * 160);
      expect(message.captureStartTime).toBe(12.5);
    });
    const posted = messages.flatMap((m) => Array.from(m.samples));
    // Streaming waits for the filter's look-ahead, so it has posted a prefix of the offline signal: compare it.
    expect(posted.length).toBeGreaterThan(15000);
    let worst = 0;
    posted.forEach((value, i) => (worst = Math.max(worst, Math.abs(value - offline[i]!))));
    expect(worst).toBeLessThan(1e-6);
  });

  it('mixes stereo down to the same mono', () => {
    const mono = capture(signal);
    const stereo = capture(signal, { stereo: true });
    expect(stereo.map((m) => Array.from(m.samples))).toEqual(mono.map((m) => Array.from(m.samples)));
  });

  it('posts chunks of its plan’s lengths in turn, then repeats the plan from repeatFrom', () => {
    const messages = capture(signal, { plan: { chunkSamples: [880, 640, 320], repeatFrom: 1 } });
    const lengths = messages.map((message) => message.samples.length);
    expect(lengths.slice(0, 6)).toEqual([880, 640, 320, 640, 320, 640]);
    messages.forEach((message, k) =>
      expect(message.firstSample).toBe(lengths.slice(0, k).reduce((sum, length) => sum + length, 0)),
    );
  });

  it('posts the same samples whatever the plan: only where the chunks end differs', () => {
    const fixed = capture(signal).flatMap((m) => Array.from(m.samples));
    const planned = capture(signal, { plan: { chunkSamples: [880, 640], repeatFrom: 1 } }).flatMap((m) =>
      Array.from(m.samples),
    );
    expect(planned.length).toBeGreaterThan(14000);
    expect(planned).toEqual(fixed.slice(0, planned.length));
  });

  it('stamps sample 0 from the blocks after a first block whose currentTime was stale (early)', () => {
    const processor = new Capture({ processorOptions: { targetRateHz: 16000, ...EVERY_160 } });
    const messages: CaptureMessage[] = [];
    processor.port.postMessage = (message) => messages.push(message as CaptureMessage);
    const quantumSeconds = 128 / CONTEXT_RATE_HZ;
    try {
      for (let block = 0; block < 40; block += 1) {
        // Block 0 is rendered at 12.6 s but sees 12.5 s; every later block sees its true time.
        scope.currentTime = block === 0 ? 12.5 : 12.6 + block * quantumSeconds;
        processor.process([[signal.subarray(block * 128, (block + 1) * 128)]]);
      }
    } finally {
      scope.currentTime = 12.5;
    }
    expect(messages.length).toBeGreaterThan(2);
    for (const message of messages) expect(message.captureStartTime).toBeCloseTo(12.6, 9);
  });

  it('counts a block without input as silence, keeping the clock continuous', () => {
    const withGap = capture(signal, { gapBlocks: [50] });
    const posted = withGap.flatMap((m) => Array.from(m.samples));
    // Blocks 0-49 then 128 input frames of silence then the rest: 128 / 3 samples later at 16 kHz.
    const offline = resample(
      Float32Array.from([...signal.subarray(0, 50 * 128), ...new Float32Array(128), ...signal.subarray(50 * 128)]),
      48000,
      16000,
    );
    let worst = 0;
    posted.forEach((value, i) => (worst = Math.max(worst, Math.abs(value - offline[i]!))));
    expect(worst).toBeLessThan(1e-6);
  });

  it('turns NaN into silence and clips ±Infinity and overshoot to full scale, so every posted sample is finite', () => {
    const broken = signal.slice();
    broken.fill(NaN, 1000, 1300);
    broken[5000] = Infinity;
    broken[5001] = -Infinity;
    broken.fill(3, 9000, 9100);
    const sanitized = broken.map((value) => (Number.isNaN(value) ? 0 : Math.max(-1, Math.min(1, value))));
    const posted = capture(broken).flatMap((m) => Array.from(m.samples));
    expect(posted.every(Number.isFinite)).toBe(true);
    const offline = resample(sanitized, 48000, 16000);
    let worst = 0;
    posted.forEach((value, i) => (worst = Math.max(worst, Math.abs(value - offline[i]!))));
    expect(worst).toBeLessThan(1e-6);
  });
});
