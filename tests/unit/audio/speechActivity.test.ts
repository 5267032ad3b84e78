import { describe, expect, it } from 'vitest';
import { SpeechActivityDetector } from '../../../src/audio/speechActivity.ts';

/** 16 kHz: `silence` s of −80 dBFS noise-free zeros, `tone` s of a −12 dBFS tone, then silence again. */
function burst(silence: number, tone: number): Float32Array {
  const rate = 16000;
  const samples = new Float32Array(Math.round((2 * silence + tone) * rate));
  const from = Math.round(silence * rate);
  for (let i = 0; i < tone * rate; i += 1) samples[from + i] = 0.35 * Math.sin((2 * Math.PI * 220 * i) / rate);
  return samples;
}

describe('speech activity', () => {
  it('starts at the onset and ends at the offset, on the stream clock', () => {
    const detector = new SpeechActivityDetector(16000);
    const events = [...detector.push(burst(0.5, 1), 100), ...detector.flush(100)];
    expect(events.map((e) => e.kind)).toEqual(['speechstart', 'speechend']);
    expect(events[0]!.time).toBeCloseTo(100.5, 2);
    expect(events[1]!.time).toBeCloseTo(101.5, 2);
  });

  it('gives the same events whatever the chunking', () => {
    const signal = burst(0.3, 0.6);
    const whole = new SpeechActivityDetector(16000).push(signal, 0);
    const chunked = new SpeechActivityDetector(16000);
    const events = [];
    for (let i = 0; i < signal.length; i += 333) events.push(...chunked.push(signal.subarray(i, i + 333), 0));
    expect(events).toEqual(whole);
  });

  it('does not end speech on a pause shorter than the hangover', () => {
    const rate = 16000;
    const signal = new Float32Array(rate * 2);
    for (let i = 0; i < signal.length; i += 1) {
      const t = i / rate;
      const inPause = t > 0.8 && t < 0.95; // 150 ms < 250 ms hangover
      signal[i] = t > 0.2 && t < 1.6 && !inPause ? 0.3 * Math.sin(i / 7) : 0;
    }
    const events = new SpeechActivityDetector(rate).push(signal, 0);
    expect(events.map((e) => e.kind)).toEqual(['speechstart', 'speechend']);
  });
});
