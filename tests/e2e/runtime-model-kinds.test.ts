// One SpeechFace, two models picked by source kind, in Chromium: `model: { live, playback }` with the energy→jaw
// model for live sources and the random-weight default-preset model for playback. A bufferSource's frames are the
// playback model's (equal to that model run alone on the same recording, unlike the live model's), and the fake
// microphone's frames then carry the live model's signature (only the jaw moves), which the playback model alone
// on the same recording does not have. Both kinds share one analysis Worker, each job naming its model.
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { join } from 'node:path';
import type { BrowserContext } from 'playwright-core';
import type { ViteDevServer } from 'vite';
import { REPOSITORY_ROOT, launchChromium } from './browser.ts';
import { speechBetweenSilences } from './demoFixtures.ts';
import { ENERGY_JAW_MODEL, servedPath, startRuntimeServer } from './runtime-server.ts';

const RANDOM_DEFAULT_MODEL = join(REPOSITORY_ROOT, 'tests/fixtures/models/random-default.json');
/** FAP units: the worker's block analysis against the main thread's whole-signal one (float32 rounding). */
const TOLERANCE = 1e-2;

interface Outcome {
  /** bufferSource 'frame' events on the two-model SpeechFace: index and values of the model's FAPs. */
  played: { index: number; values: number[] }[];
  /** The same recording analysed alone by each model (analyzeAudio on the main thread). */
  alonePlayback: number[][];
  aloneLive: number[][];
  /** Microphone 'frame' events on the same SpeechFace, after the buffer: FAP 3 and the largest |other FAP|. */
  microphone: { jaw: number; largestOther: number }[];
  /** The largest |FAP| other than 3 in the playback model's frames alone. */
  playbackAloneLargestOther: number;
  modelNames: { beforeConnect: string; afterBuffer: string; afterMicrophone: string };
  faps: { live: number[]; playback: number[] };
  errors: string[];
}

describe('a live and a playback model on one SpeechFace in Chromium', () => {
  let server: ViteDevServer;
  let browser: BrowserContext;
  let close: () => Promise<void>;
  let outcome: Outcome;
  const wav = speechBetweenSilences(0.5);

  beforeAll(async () => {
    let url: string;
    ({ server, url } = await startRuntimeServer());
    ({ browser, close } = await launchChromium({ fakeMicrophoneWav: wav.path }));
    const page = await browser.newPage();
    const pageErrors: string[] = [];
    page.on('pageerror', (error) => pageErrors.push(String(error)));
    await page.goto(`${url}tests/e2e/runtime-page.html`, { waitUntil: 'domcontentloaded', timeout: 120_000 });
    await page.waitForFunction(() => window.pageReady === true, undefined, { timeout: 120_000 });
    outcome = await page.evaluate(
      async ({ liveUrl, playbackUrl, wavUrl }) => {
        const sf = window.speechface;
        const speech = await sf.SpeechFace.create({
          model: { live: liveUrl, playback: playbackUrl },
          loadTimeoutSeconds: Infinity,
        });
        const errors: string[] = [];
        speech.on('error', (error) => errors.push(error.message));
        const beforeConnect = speech.model.sidecar.name;
        const faps = {
          live: [...speech.models.live.sidecar.output.faps],
          playback: [...speech.models.playback.sidecar.output.faps],
        };

        const decoded = await speech.context.decodeAudioData(await (await fetch(wavUrl)).arrayBuffer());
        const mono = decoded.getChannelData(0).slice();
        const played: Outcome['played'] = [];
        const stopBuffer = speech.on('frame', (frame) =>
          played.push({ index: frame.index, values: faps.playback.map((fap) => frame.values[fap]!) }),
        );
        let ended = false;
        speech.on('sourceend', () => (ended = true));
        await speech.connect(sf.bufferSource(decoded));
        const afterBuffer = speech.model.sidecar.name;
        // Guard: 60 s of page time past the recording's length.
        const giveUp = performance.now() + (decoded.duration + 60) * 1000;
        const lastIndex = Math.ceil(decoded.duration * speech.model.sidecar.output.frameRateHz - 1e-9) - 1;
        await window.renderUntil(
          speech,
          () => (ended && played.some((frame) => frame.index === lastIndex)) || performance.now() > giveUp,
        );
        stopBuffer();

        const microphone: Outcome['microphone'] = [];
        speech.on('frame', (frame) => {
          let largestOther = 0;
          for (const fap of faps.live)
            if (fap !== 3) largestOther = Math.max(largestOther, Math.abs(frame.values[fap]!));
          microphone.push({ jaw: frame.values[3]!, largestOther });
        });
        await speech.connect(sf.microphoneSource());
        const afterMicrophone = speech.model.sidecar.name;
        // 2.5 s of the looped recording (speech and silence) at 25 frames/s, or 60 s of page time.
        const micGiveUp = performance.now() + 60_000;
        await window.renderUntil(speech, () => microphone.length >= 63 || performance.now() > micGiveUp);
        await speech.dispose();

        const alone = async (url: string, ids: number[]) => {
          const model = await sf.loadModel(url, { timeoutSeconds: Infinity });
          const frames = await sf.analyzeAudio(model, mono, decoded.sampleRate);
          await model.dispose();
          return frames.map((frame) => ids.map((fap) => frame.values[fap]!));
        };
        const alonePlayback = await alone(playbackUrl, faps.playback);
        const aloneLive = await alone(liveUrl, faps.playback);
        const jawColumn = faps.playback.indexOf(3);
        let playbackAloneLargestOther = 0;
        for (const row of alonePlayback)
          row.forEach((value, k) => {
            if (k !== jawColumn) playbackAloneLargestOther = Math.max(playbackAloneLargestOther, Math.abs(value));
          });
        return {
          played,
          alonePlayback,
          aloneLive,
          microphone,
          playbackAloneLargestOther,
          modelNames: { beforeConnect, afterBuffer, afterMicrophone },
          faps,
          errors,
        };
      },
      {
        liveUrl: servedPath(ENERGY_JAW_MODEL),
        playbackUrl: servedPath(RANDOM_DEFAULT_MODEL),
        wavUrl: servedPath(wav.path),
      },
    );
    expect(pageErrors).toEqual([]);
    expect(outcome.errors).toEqual([]);
  }, 240_000);

  afterAll(async () => {
    await close?.();
    await server?.close();
  });

  const largestDifference = (frames: Outcome['played'], reference: number[][]): number => {
    let worst = 0;
    for (const frame of frames)
      frame.values.forEach((value, k) => (worst = Math.max(worst, Math.abs(value - reference[frame.index]![k]!))));
    return worst;
  };

  it('names the model of the source connected last', () => {
    expect(outcome.modelNames).toEqual({
      beforeConnect: 'energy-jaw',
      afterBuffer: 'random-default',
      afterMicrophone: 'energy-jaw',
    });
  });

  it("gives a bufferSource the playback model's frames: that model's alone on the recording, not the live one's", () => {
    expect(outcome.played.length).toBe(outcome.alonePlayback.length);
    const fromPlayback = largestDifference(outcome.played, outcome.alonePlayback);
    const fromLive = largestDifference(outcome.played, outcome.aloneLive);
    console.log(
      `bufferSource: largest |frame − playback alone| ${fromPlayback.toExponential(2)}, − live alone ${fromLive}`,
    );
    expect(fromPlayback).toBeLessThan(TOLERANCE);
    expect(fromLive).toBeGreaterThan(10);
  });

  it("gives the microphone the live model's frames: only the jaw moves, which the playback model's do not", () => {
    expect(outcome.microphone.length).toBeGreaterThanOrEqual(63);
    expect(Math.max(...outcome.microphone.map((frame) => frame.largestOther))).toBe(0);
    expect(Math.max(...outcome.microphone.map((frame) => frame.jaw))).toBeGreaterThan(200); // the speech
    expect(Math.min(...outcome.microphone.map((frame) => frame.jaw))).toBeLessThan(20); // the silence
    expect(outcome.playbackAloneLargestOther).toBeGreaterThan(10);
  });
});
