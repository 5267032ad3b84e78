// The core runtime scenarios in a second engine: Firefox ESR (Gecko's WebAudio and AudioWorklet, SpiderMonkey's
// WebAssembly), driven over WebDriver BiDi, on the same test page and with the same recorders as the Chromium files
// (runtime-playback, runtime-microphone, runtime-faults). Firefox's fake microphone plays a steady tone, not a file,
// so the live test checks the capture clock and the face's answer to the tone's level instead of speech and silence
// (docs/browsers.md says what else differs). One Firefox and one tab for the whole file: each scenario makes its own
// SpeechFace and AudioContext, and disposes them.
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import type { ViteDevServer } from 'vite';
import { speechBetweenSilences } from './demoFixtures.ts';
import { launchFirefox, type Page } from './firefox.ts';
import { ENERGY_JAW_MODEL, servedPath, startRuntimeServer } from './runtime-server.ts';
import { recordMicrophone, recordPlayback, type LiveRecord, type PlaybackRecord } from './runtimeRecorders.ts';

const mean = (values: number[]): number => values.reduce((sum, value) => sum + value, 0) / values.length;

describe('the runtime in Firefox', () => {
  let server: ViteDevServer;
  let url: string;
  let close: (() => Promise<void>) | undefined;
  let page: Page;
  /** The tab's uncaught errors, from the start. */
  const errors: string[] = [];
  const modelUrl = servedPath(ENERGY_JAW_MODEL);
  const wav = speechBetweenSilences(1.5);

  beforeAll(async () => {
    ({ server, url } = await startRuntimeServer());
    const firefox = await launchFirefox();
    close = firefox.close;
    page = await firefox.browser.newPage();
    page.on('pageerror', (error) => errors.push(String(error)));
    await page.goto(`${url}tests/e2e/runtime-page.html`, { waitUntil: 'domcontentloaded', timeout: 120_000 });
    await page.waitForFunction(() => window.pageReady === true, { timeout: 120_000 });
  });

  afterAll(async () => {
    await close?.();
    await server?.close();
  });

  it('loads the test page with the runtime, an AudioWorklet and a running AudioContext', async () => {
    const found = await page.evaluate(async () => {
      const context = new AudioContext();
      await context.resume();
      const result = {
        userAgent: navigator.userAgent,
        runtime: typeof window.speechface.SpeechFace.create,
        worklet: typeof context.audioWorklet?.addModule,
        state: context.state,
      };
      await context.close();
      return result;
    });
    console.log(`Firefox: ${found.userAgent}`);
    expect(found).toMatchObject({ runtime: 'function', worklet: 'function', state: 'running' });
    expect(found.userAgent).toContain('Firefox/');
    expect(errors).toEqual([]);
  });

  describe('playing a speech WAV between silences', () => {
    let record: PlaybackRecord;
    let startTime: number;

    beforeAll(async () => {
      record = await recordPlayback(page, modelUrl, servedPath(wav.path));
      startTime = record.scheduledStart.when;
      expect(errors).toEqual([]);
    });

    it('emits every model frame, placed at the context time its samples play, and ends with sourceend', () => {
      expect(record.states).toEqual(['idle', 'running', 'disposed']);
      expect(record.sourceEnded).toBe(true);
      expect(record.frames.length).toBe(Math.ceil(record.durationSeconds * record.frameRateHz - 1e-9));
      record.frames.forEach((frame, n) => expect(frame.time - startTime).toBeCloseTo(n / record.frameRateHz, 6));
    });

    it('opens the jaw in speech and closes it in silence', () => {
      const at = (from: number, to: number) =>
        record.frames.filter((f) => f.time - startTime >= from && f.time - startTime < to).map((f) => f.jaw);
      const during = at(record.onsetSeconds + 0.1, record.offsetSeconds - 0.1);
      console.log(`Firefox, jaw (FAP 3) mean in speech ${mean(during).toFixed(1)}`);
      expect(mean(during)).toBeGreaterThan(200);
      expect(Math.max(...at(0, record.onsetSeconds - 0.1))).toBeLessThan(20);
      expect(Math.max(...at(record.offsetSeconds + 0.1, wav.totalSeconds))).toBeLessThan(20);
    });

    it('moves the shown face with the sound: rendered frames show the open jaw while the speech plays', () => {
      // What update() showed at each animation frame, against the display clock (Firefox's output clock).
      const shown = record.ticks.filter(
        (tick) =>
          tick.displayTime > startTime + record.onsetSeconds + 0.1 &&
          tick.displayTime < startTime + record.offsetSeconds - 0.1,
      );
      expect(shown.length, 'animation frames shown during the speech').toBeGreaterThan(10);
      expect(Math.max(...shown.map((tick) => tick.jaw)), 'widest jaw shown in speech').toBeGreaterThan(300);
      const frames = record.frames;
      let worst = 0;
      for (const tick of record.ticks.filter((t) => t.displayTime >= frames[0]!.time)) {
        const after = frames.findIndex((frame) => frame.time > tick.displayTime);
        if (after <= 0) continue;
        const [a, b] = [frames[after - 1]!, frames[after]!];
        const expected = a.jaw + ((b.jaw - a.jaw) * (tick.displayTime - a.time)) / (b.time - a.time);
        worst = Math.max(worst, Math.abs(tick.jaw - expected));
      }
      expect(worst, 'largest |shown − interpolated| FAP 3, FAP units').toBeLessThan(1e-2);
    });
  });

  describe("listening to Firefox's fake microphone (a steady tone)", () => {
    let record: LiveRecord;
    /** The tone's RMS level, dBFS, measured apart from the library with an AnalyserNode. */
    let toneDbfs: number;
    const listenSeconds = 3;

    beforeAll(async () => {
      toneDbfs = await page.evaluate(async () => {
        const stream = await navigator.mediaDevices.getUserMedia({ audio: true });
        const context = new AudioContext();
        const analyser = context.createAnalyser();
        analyser.fftSize = 2048;
        context.createMediaStreamSource(stream).connect(analyser);
        await context.resume();
        const samples = new Float32Array(analyser.fftSize);
        let loudest = -Infinity;
        // One second of the context's clock once the tone is heard (a loaded machine may start audio late); the
        // guard of 20 s of page time ends a silent microphone, whose -Infinity the assertion then shows.
        let heardAt = Infinity;
        const giveUpMs = performance.now() + 20_000;
        while (context.currentTime < heardAt + 1 && performance.now() < giveUpMs) {
          await new Promise((resolve) => setTimeout(resolve, 50));
          analyser.getFloatTimeDomainData(samples);
          const rms = Math.sqrt(samples.reduce((sum, value) => sum + value * value, 0) / samples.length);
          loudest = Math.max(loudest, 20 * Math.log10(rms));
          if (rms > 0 && heardAt === Infinity) heardAt = context.currentTime;
        }
        for (const track of stream.getTracks()) track.stop();
        await context.close();
        return loudest;
      });
      record = await recordMicrophone(page, modelUrl, listenSeconds);
      expect(errors).toEqual([]);
      expect(record.errors).toEqual([]);
    });

    it('delivers model frames continuously at the model rate, on the capture clock', () => {
      const times = record.frames.map((frame) => frame.time);
      expect(times[times.length - 1]! - times[0]!, 'capture-clock span of the frames, s').toBeGreaterThanOrEqual(
        listenSeconds,
      );
      const steps = times.slice(1).map((time, n) => time - times[n]!);
      expect(Math.max(...steps.map((step) => Math.abs(step - 1 / record.frameRateHz)))).toBeLessThan(1e-6);
      expect(record.frames.every((frame) => Number.isFinite(frame.jaw))).toBe(true);
    });

    it("opens the jaw as far as the tone's level says, and hears it as speech", () => {
      // The energy→jaw model opens by 400·sigmoid((E + 45 dB) / 4 dB): a tone well above −45 dBFS opens it nearly
      // fully on every frame once its context window is filled (the first half second is left out).
      const settled = record.frames.filter((frame) => frame.time - record.frames[0]!.time > 0.5).map((f) => f.jaw);
      const expected = 400 / (1 + Math.exp(-(toneDbfs + 45) / 4));
      console.log(
        `Firefox fake microphone: tone ${toneDbfs.toFixed(1)} dBFS (model says jaw ${expected.toFixed(0)}); live jaw ` +
          `mean ${mean(settled).toFixed(1)}, min ${Math.min(...settled).toFixed(1)} over ${settled.length} frames; ` +
          `AudioContext at ${record.contextRateHz} Hz`,
      );
      expect(toneDbfs, 'the fake tone, dBFS').toBeGreaterThan(-35);
      expect(Math.min(...settled)).toBeGreaterThan(300);
      expect(Math.abs(mean(settled) - expected), 'live jaw mean − the jaw the tone level gives').toBeLessThan(10);
      expect(record.speechEvents[0]?.kind).toBe('speechstart');
    });
  });

  it('turns a missing model into MODEL_LOAD_FAILED naming the URL and the fix', async () => {
    const outcome = await page.evaluate(async () => {
      const { SpeechFace } = window.speechface;
      try {
        await SpeechFace.create({ model: '/no/such/model.json', loadTimeoutSeconds: Infinity });
        return { code: 'created', message: '' };
      } catch (error) {
        const typed = error as { code?: string; message?: string };
        return { code: typed.code ?? 'untyped', message: typed.message ?? '' };
      }
    });
    expect(outcome.code).toBe('MODEL_LOAD_FAILED');
    expect(outcome.message).toContain('/no/such/model.json');
    expect(outcome.message).toMatch(/Fix: /);
    expect(errors).toEqual([]);
  });
});
