// pushSource's latency in headless Chromium, for `node scripts/bench-runtime.mjs` (prints, never fails on a figure):
// what a new utterance adds between its first append() and its first sample played (the chunk's scheduled start
// minus the context time at the append; PushPlayback starts it the model's look-ahead + 50 ms ahead, the goal), and
// how far ahead of that sound the first chunk's frames were ready (its scheduled start minus the context time when
// its append() resolved, which it does once the chunk's frames are in): positive, the face is ready before the
// voice. With the analysis Worker (the default) and on the main thread, the shipped default model, a 0.2 s chunk of
// speech at 44.1 kHz per utterance, utterances interrupted in between; the context clock advances in render quanta.
// And how long each `SpeechFace.create()` took (worker first, on a fresh page; then main, its files cached).
import { launchChromium } from '../tests/e2e/browser.ts';
import { speechBetweenSilences } from '../tests/e2e/demoFixtures.ts';
import { servedPath, startRuntimeServer } from '../tests/e2e/runtime-server.ts';
import { openRuntimePage } from '../tests/e2e/runtimeTestPage.ts';

export interface PushLatency {
  analysisThread: 'worker' | 'main';
  lookaheadMs: number;
  /** `SpeechFace.create()` (the default model; with the Worker: the Worker's start, its model and warm-up), ms. */
  createMs: number;
  /** Per utterance: first append → first sample played, ms. */
  leadMs: number[];
  /** Per utterance: frames of the first chunk ready → its first sample played, ms. */
  readyAheadMs: number[];
}

export async function measurePushLatency(utterances = 5): Promise<PushLatency[]> {
  const wav = speechBetweenSilences(0.2);
  const { server, url } = await startRuntimeServer();
  const { browser, close } = await launchChromium();
  try {
    const page = await openRuntimePage(browser, url);
    return await page.evaluate(
      async ({ wavUrl, utterances }) => {
        const { SpeechFace, pushSource } = window.speechface;
        const rate = 44_100;
        const bytes = await (await fetch(wavUrl)).arrayBuffer();
        const speechSamples = (await new OfflineAudioContext(1, 1, rate).decodeAudioData(bytes)).getChannelData(0);
        const results = [];
        for (const analysisThread of ['worker', 'main'] as const) {
          const createStarted = performance.now();
          const speech = await SpeechFace.create({ analysisThread, loadTimeoutSeconds: Infinity });
          const createMs = performance.now() - createStarted;
          const tts = pushSource();
          await speech.connect(tts);
          const result = {
            analysisThread,
            lookaheadMs: speech.models.playback.sidecar.lookaheadSeconds * 1000,
            createMs,
            leadMs: [] as number[],
            readyAheadMs: [] as number[],
          };
          for (let n = 0; n < utterances; n += 1) {
            const chunk = speechSamples.slice(0, Math.round(0.2 * rate));
            const before = window.scheduledStarts.length;
            const appendedAt = speech.context.currentTime;
            const appended = tts.append(chunk, rate);
            const start = window.scheduledStarts[before]?.when ?? Number.NaN;
            await appended;
            const readyAt = speech.context.currentTime;
            result.leadMs.push((start - appendedAt) * 1000);
            result.readyAheadMs.push((start - readyAt) * 1000);
            await tts.flush();
            await new Promise((resolve) => setTimeout(resolve, 400));
            tts.interrupt(); // the next append starts a new utterance
          }
          results.push(result);
          await speech.dispose();
        }
        return results;
      },
      { wavUrl: servedPath(wav.path), utterances },
    );
  } finally {
    await close();
    await server.close();
  }
}

export function formatPushLatency(figures: readonly PushLatency[]): string[] {
  const range = (values: readonly number[]): string => {
    const sorted = [...values].sort((a, b) => a - b);
    return `median ${sorted[Math.floor(sorted.length / 2)]!.toFixed(1)} ms (${sorted[0]!.toFixed(1)}–${sorted[sorted.length - 1]!.toFixed(1)})`;
  };
  return figures.map(
    (figure) =>
      `pushSource (${figure.analysisThread === 'worker' ? 'analysis Worker' : 'main thread'}), first append → first ` +
      `sample played: ${range(figure.leadMs)} over ${figure.leadMs.length} utterances (goal ≤ look-ahead ` +
      `${figure.lookaheadMs.toFixed(1)} + 50 ms); the first chunk's frames ready ${range(figure.readyAheadMs)} ` +
      `before its sound; create() ${figure.createMs.toFixed(0)} ms`,
  );
}
