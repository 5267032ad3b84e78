// A playback source in real Chromium: a speech WAV between silences, analysed ahead and played; the face's
// mouth must open in speech and close in silence, and each model frame must be placed at the context time its
// samples are scheduled to play, and shown when the output clock reaches it. Timing is checked against the schedule
// itself (deterministic under any load); the wall-clock sync figure is printed by scripts/bench-runtime.mjs.
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import type { BrowserContext, Page } from 'playwright-core';
import type { ViteDevServer } from 'vite';
import { launchChromium } from './browser.ts';
import { speechBetweenSilences } from './demoFixtures.ts';
import { ENERGY_JAW_MODEL, servedPath, startRuntimeServer } from './runtime-server.ts';
import { recordPlayback, type PlaybackRecord } from './runtimeRecorders.ts';

describe('a buffer source in Chromium', () => {
  let server: ViteDevServer;
  let url: string;
  let browser: BrowserContext;
  let close: () => Promise<void>;
  let page: Page;
  let record: PlaybackRecord;
  /** Context time at which the buffer's first sample plays (the node's scheduled start), s. */
  let startTime: number;
  const silenceSeconds = 1.5;
  const wav = speechBetweenSilences(silenceSeconds);

  beforeAll(async () => {
    ({ server, url } = await startRuntimeServer());
    ({ browser, close } = await launchChromium());
    page = await browser.newPage();
    const errors: string[] = [];
    page.on('pageerror', (error) => errors.push(String(error)));
    await page.goto(`${url}tests/e2e/runtime-page.html`, { waitUntil: 'domcontentloaded', timeout: 120_000 });
    await page.waitForFunction(() => window.pageReady === true, undefined, { timeout: 120_000 });
    record = await recordPlayback(page, servedPath(ENERGY_JAW_MODEL), servedPath(wav.path));
    startTime = record.scheduledStart.when;
    expect(errors).toEqual([]);
  });

  afterAll(async () => {
    await close?.();
    await server?.close();
  });

  it('goes idle → running → disposed', () => {
    expect(record.states).toEqual(['idle', 'running', 'disposed']);
  });

  it('schedules the buffer ahead of the context clock and ends with sourceend', () => {
    // Asked for a time still to come, the node's first sample plays exactly then (not late, whatever the load).
    expect(record.scheduledStart.when).toBeGreaterThan(record.scheduledStart.contextTime);
    expect(record.sourceEnded).toBe(true);
  });

  it('emits every model frame of the recording, placed at the context time its samples play', () => {
    // Frame n covers the samples from n / frameRate s into the buffer, which play at startTime + n / frameRate.
    expect(record.frames.length).toBe(Math.ceil(record.durationSeconds * record.frameRateHz - 1e-9));
    record.frames.forEach((frame, n) => expect(frame.time - startTime).toBeCloseTo(n / record.frameRateHz, 6));
  });

  it('opens the mouth in speech and closes it in silence', () => {
    const at = (from: number, to: number) =>
      record.frames.filter((f) => f.time - startTime >= from && f.time - startTime < to).map((f) => f.jaw);
    const mean = (values: number[]) => values.reduce((sum, v) => sum + v, 0) / values.length;
    const before = at(0, record.onsetSeconds - 0.1);
    const during = at(record.onsetSeconds + 0.1, record.offsetSeconds - 0.1);
    const after = at(record.offsetSeconds + 0.1, wav.totalSeconds);
    console.log(
      `jaw (FAP 3) mean: silence before ${mean(before).toFixed(1)}, speech ${mean(during).toFixed(1)}, silence after ${mean(after).toFixed(1)}`,
    );
    // The energy→jaw test model opens to 400 above −45 dBFS; espeak's short pauses inside speech pull the mean down.
    expect(mean(during)).toBeGreaterThan(200);
    expect(Math.max(...before)).toBeLessThan(20);
    expect(Math.max(...after)).toBeLessThan(20);
  });

  it('reports speech start and end where the speech is', () => {
    const start = record.speechEvents.find((e) => e.kind === 'speechstart');
    const end = record.speechEvents.find((e) => e.kind === 'speechend');
    console.log(
      `speech onset ${record.onsetSeconds.toFixed(3)} s; speechstart at ${(start!.time - startTime).toFixed(3)} s`,
    );
    expect(start!.time - startTime).toBeGreaterThan(record.onsetSeconds - 0.05);
    expect(start!.time - startTime).toBeLessThan(record.onsetSeconds + 0.1);
    console.log(
      `speech offset ${record.offsetSeconds.toFixed(3)} s; speechend at ${(end!.time - startTime).toFixed(3)} s`,
    );
    expect(end!.time - startTime).toBeGreaterThan(record.offsetSeconds - 0.05);
    expect(end!.time - startTime).toBeLessThan(record.offsetSeconds + 0.1);
  });

  it('places the speech onset within one model frame of when its sample plays', () => {
    // From the schedule: the onset sample plays at startTime + onsetSeconds; the first frame whose jaw is past
    // half open (200 of the energy→jaw model's 400) is placed within one model frame of that.
    const onsetTime = startTime + record.onsetSeconds;
    const opened = record.frames.find((frame) => frame.jaw > 200);
    expect(opened, 'a frame with the jaw past half open').toBeDefined();
    console.log(`first open frame − onset sample's play time: ${((opened!.time - onsetTime) * 1000).toFixed(1)} ms`);
    expect(Math.abs(opened!.time - onsetTime)).toBeLessThanOrEqual(1 / record.frameRateHz);
  });

  it('shows, at every rendered frame, the model frames interpolated at the instant the output clock says is heard', () => {
    // The face at display time t is the frames placed around t (linear interpolation), so what is shown is what
    // plays then: together with the placement above, the face follows the sound by the schedule, under any load.
    const frames = record.frames;
    const covered = record.ticks.filter(
      (tick) => tick.displayTime >= frames[0]!.time && tick.displayTime <= frames[frames.length - 1]!.time,
    );
    expect(covered.length).toBeGreaterThan(0);
    let worst = 0;
    for (const tick of covered) {
      const after = frames.findIndex((frame) => frame.time > tick.displayTime);
      const [a, b] = after < 0 ? [frames[frames.length - 1]!, undefined] : [frames[after - 1]!, frames[after]!];
      const expected = b ? a.jaw + ((b.jaw - a.jaw) * (tick.displayTime - a.time)) / (b.time - a.time) : a.jaw;
      worst = Math.max(worst, Math.abs(tick.jaw - expected));
    }
    expect(worst, 'largest |shown − interpolated| FAP 3, FAP units (float32 rounding)').toBeLessThan(1e-2);
  });

  it('with the shipped default model (the default option), opens the jaw in speech more than in silence', async () => {
    const frames = await page.evaluate(async (wavUrl) => {
      const { SpeechFace, bufferSource } = window.speechface;
      // The default model (public/models/default.{json,onnx}); no load timeout on a loaded machine.
      const speech = await SpeechFace.create({ loadTimeoutSeconds: Infinity });
      const frames: { time: number; jaw: number }[] = [];
      speech.on('frame', (frame) => frames.push({ time: frame.time, jaw: frame.values[3] ?? NaN }));
      let ended = false;
      speech.on('sourceend', () => (ended = true));
      await speech.connect(bufferSource(wavUrl));
      await window.renderUntil(speech, () => ended);
      await speech.dispose();
      return frames;
    }, servedPath(wav.path));
    const start = frames[0]!.time;
    const mean = (from: number, to: number) => {
      const values = frames.filter((f) => f.time - start >= from && f.time - start < to).map((f) => f.jaw);
      return values.reduce((sum, v) => sum + v, 0) / values.length;
    };
    const before = mean(0, record.onsetSeconds - 0.1);
    const during = mean(record.onsetSeconds + 0.1, record.offsetSeconds - 0.1);
    const after = mean(record.offsetSeconds + 0.2, wav.totalSeconds);
    console.log(
      `shipped default model, open_jaw (FAP 3) mean: ${before.toFixed(1)} before, ${during.toFixed(1)} in speech, ` +
        `${after.toFixed(1)} after`,
    );
    expect(frames.every((f) => Number.isFinite(f.jaw))).toBe(true);
    expect(during).toBeGreaterThan(2 * Math.max(before, after));
  });
});
