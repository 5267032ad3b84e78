// The live path in real Chromium: the fake microphone plays a speech WAV between silences (looped) through the
// capture AudioWorklet, the streaming features and onnxruntime-web; frames must arrive without gaps on the capture
// clock and the mouth must follow the speech. How late and how fast (figures of the machine's load) are printed by
// scripts/bench-runtime.mjs, not asserted here.
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import type { BrowserContext, Page } from 'playwright-core';
import type { ViteDevServer } from 'vite';
import { launchChromium } from './browser.ts';
import { speechBetweenSilences } from './demoFixtures.ts';
import { ENERGY_JAW_MODEL, servedPath, startRuntimeServer } from './runtime-server.ts';
import { recordMicrophone, type LiveRecord } from './runtimeRecorders.ts';

async function openPage(browser: BrowserContext, url: string): Promise<Page> {
  const page = await browser.newPage();
  await page.goto(`${url}tests/e2e/runtime-page.html`, { waitUntil: 'domcontentloaded', timeout: 120_000 });
  await page.waitForFunction(() => window.pageReady === true, undefined, { timeout: 120_000 });
  return page;
}

describe('the microphone in Chromium', () => {
  let server: ViteDevServer;
  let url: string;
  let modelUrl: string;
  const wav = speechBetweenSilences(1.5);

  beforeAll(async () => {
    modelUrl = servedPath(ENERGY_JAW_MODEL);
    ({ server, url } = await startRuntimeServer());
  });

  afterAll(async () => {
    await server?.close();
  });

  describe('fed with speech between silences', () => {
    let browser: BrowserContext;
    let close: () => Promise<void>;
    let record: LiveRecord;

    beforeAll(async () => {
      ({ browser, close } = await launchChromium({ fakeMicrophoneWav: wav.path }));
      const page = await openPage(browser, url);
      const errors: string[] = [];
      page.on('pageerror', (error) => errors.push(String(error)));
      // The looped WAV one and a half times over, counted on the capture clock (not the wall clock).
      record = await recordMicrophone(page, modelUrl, wav.totalSeconds * 1.5);
      expect(errors).toEqual([]);
      expect(record.errors).toEqual([]);
    });

    afterAll(async () => {
      await close?.();
    });

    it('delivers model frames continuously at the model rate, on the capture clock', () => {
      const times = record.frames.map((frame) => frame.time);
      expect(times[times.length - 1]! - times[0]!, 'capture-clock span of the frames, s').toBeGreaterThanOrEqual(
        wav.totalSeconds * 1.5,
      );
      // No gaps, no duplicates: each frame one model period after the last.
      const steps = times.slice(1).map((time, n) => time - times[n]!);
      expect(Math.max(...steps.map((step) => Math.abs(step - 1 / record.frameRateHz)))).toBeLessThan(1e-6);
      expect(record.frames.every((frame) => Number.isFinite(frame.jaw))).toBe(true);
    });

    it('opens the mouth in speech and closes it in silence', () => {
      // Speech intervals from the runtime's level detector (an RMS, independent of the model's features).
      const intervals: [number, number][] = [];
      let start: number | undefined;
      for (const event of record.speechEvents) {
        if (event.kind === 'speechstart') start = event.time;
        else if (start !== undefined) {
          intervals.push([start, event.time]);
          start = undefined;
        }
      }
      expect(intervals.length).toBeGreaterThanOrEqual(1);
      const inside = (time: number, margin: number) =>
        intervals.some(([a, b]) => time >= a - margin && time <= b + margin);
      const speech = record.frames.filter((f) => inside(f.time, -0.1)).map((f) => f.jaw);
      const silence = record.frames.filter(
        (f) => !inside(f.time, 0.3) && (start === undefined || f.time < start - 0.3),
      );
      const mean = (values: number[]) => values.reduce((sum, v) => sum + v, 0) / values.length;
      console.log(
        `live jaw (FAP 3): speech mean ${mean(speech).toFixed(1)} over ${speech.length} frames, silence max ` +
          `${Math.max(...silence.map((f) => f.jaw)).toFixed(1)} over ${silence.length} frames`,
      );
      expect(speech.length).toBeGreaterThan(25);
      expect(silence.length).toBeGreaterThan(25);
      expect(mean(speech)).toBeGreaterThan(200);
      expect(Math.max(...silence.map((f) => f.jaw))).toBeLessThan(20);
    });

    it('reports a latency no lower than its algorithmic floor, and a processing time', () => {
      // Causal: a frame cannot exist before the samples of its look-ahead were captured, however loaded the machine.
      const { algorithmicSeconds, processingSeconds, totalSeconds } = record.latency;
      expect(algorithmicSeconds).toBeGreaterThan(0);
      expect(totalSeconds).toBeGreaterThan(algorithmicSeconds - 0.005);
      expect(processingSeconds).toBeGreaterThan(0);
    });
  });

  it('turns a refused permission into MICROPHONE_PERMISSION_DENIED', async () => {
    const { browser, close } = await launchChromium({
      extraArgs: ['--use-fake-device-for-media-stream', '--deny-permission-prompts'],
    });
    try {
      const page = await openPage(browser, url);
      const outcome = await page.evaluate(async (modelUrl) => {
        const { SpeechFace, microphoneSource } = window.speechface;
        const speech = await SpeechFace.create({ model: modelUrl, loadTimeoutSeconds: Infinity });
        try {
          await speech.connect(microphoneSource());
          return { code: 'connected', message: '', state: speech.state };
        } catch (error) {
          const typed = error as { code?: string; message?: string };
          return { code: typed.code ?? 'untyped', message: typed.message ?? '', state: speech.state };
        } finally {
          await speech.dispose();
        }
      }, modelUrl);
      expect(outcome.code).toBe('MICROPHONE_PERMISSION_DENIED');
      expect(outcome.message).toMatch(/Fix: allow microphone access/);
      expect(outcome.state).toBe('idle');
    } finally {
      await close();
    }
  });

  it('says AUDIO_CONTEXT_SUSPENDED while the context is held suspended, and works after resume()', async () => {
    // Headless Chromium under automation lets audio start without a gesture whatever the flags, so the policy is
    // emulated as Chrome applies it: the context is suspended and resume() stays pending until a user gesture.
    const { browser, close } = await launchChromium();
    try {
      const page = await openPage(browser, url);
      const before = await page.evaluate(async (modelUrl) => {
        const { SpeechFace, pushSource } = window.speechface;
        const context = new AudioContext();
        await context.suspend();
        const realResume = context.resume.bind(context);
        context.resume = () => new Promise<void>(() => undefined); // pending until a gesture
        const speech = await SpeechFace.create({
          model: modelUrl,
          audioContext: context,
          loadTimeoutSeconds: Infinity,
        });
        const page = window as unknown as { speech: typeof speech; gesture: () => void };
        page.speech = speech;
        page.gesture = () => (context.resume = realResume);
        try {
          await speech.connect(pushSource());
          return { code: 'connected', message: '', state: speech.state };
        } catch (error) {
          const typed = error as { code?: string; message?: string };
          return { code: typed.code ?? 'untyped', message: typed.message ?? '', state: speech.state };
        }
      }, modelUrl);
      expect(before.code).toBe('AUDIO_CONTEXT_SUSPENDED');
      expect(before.message).toMatch(/call `await speechFace.resume\(\)` from a click or key handler/);
      expect(before.state).toBe('idle');
      const after = await page.evaluate(async () => {
        const { pushSource } = window.speechface;
        const page = window as unknown as { speech: import('../../src/speechface.ts').SpeechFace; gesture: () => void };
        page.gesture();
        await page.speech.resume();
        await page.speech.connect(pushSource());
        const result = { state: page.speech.state, context: page.speech.context.state };
        await page.speech.dispose();
        return result;
      });
      expect(after).toEqual({ state: 'running', context: 'running' });
    } finally {
      await close();
    }
  });
});
