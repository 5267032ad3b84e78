// The analysis Worker's live path soaked: a long stream of capture chunks (at the model's rate, one per output frame,
// as the capture worklet posts them) sent through a MessagePort to the AnalysisWorker in the runtime's test page,
// as fast as the Worker analyses them (faster than real time), in segments; after each segment, once the Worker
// has returned every frame, the JavaScript heaps of the page and of the Worker are read through the DevTools
// protocol after a full garbage collection. The signal is streamingSoak.ts's: square-wave bursts in silence.
// Shared by tests/e2e/runtime-soak.test.ts (minutes, asserted) and scripts/bench-soak.ts --worker (30 minutes).
import type { BrowserContext, CDPSession, Page } from 'playwright-core';
import { measureHeap } from './runtimeTestPage.ts';
import { SOAK_SIGNAL } from './streamingSoakRun.ts';

export interface WorkerSoakSummary {
  audioSeconds: number;
  wallSeconds: number;
  /** Output frames the Worker returned, and the frames the chunks sent complete (one per chunk). */
  frames: number;
  expectedFrames: number;
  /** Frames whose jaw (FAP 3) opened past half the test model's 400 in a burst / stayed under 5 in silence. */
  openInBursts: number;
  bursts: number;
  maxJawInSilence: number;
  /** JavaScript heap after GC (MB) after the first segment (warmed up), at the end, the largest sample: Worker, page. */
  workerHeapStartMB: number;
  workerHeapEndMB: number;
  workerHeapMaxMB: number;
  pageHeapStartMB: number;
  pageHeapEndMB: number;
  /** [audio seconds, Worker heap MB, page heap MB] at every sample. */
  heapSamples: [number, number, number][];
}

const MB = 1024 * 1024;

/**
 * The heap of a dedicated Worker of the page after a full GC, through the page's DevTools session (auto-attached to
 * its workers, messages relayed by Target.sendMessageToTarget: Playwright opens no session on a Worker itself).
 */
class WorkerHeapReader {
  private sessionId: string | undefined;
  private nextId = 1;
  private readonly pending = new Map<number, (result: unknown) => void>();

  private constructor(private readonly cdp: CDPSession) {}

  /** Attaches before the Worker starts (auto-attach sees Workers started after it). */
  static async attach(cdp: CDPSession, urlPart: string): Promise<WorkerHeapReader> {
    const reader = new WorkerHeapReader(cdp);
    cdp.on('Target.attachedToTarget', (event) => {
      if (event.targetInfo.type === 'worker' && event.targetInfo.url.includes(urlPart))
        reader.sessionId = event.sessionId;
    });
    cdp.on('Target.receivedMessageFromTarget', (event) => {
      if (event.sessionId !== reader.sessionId) return;
      const message = JSON.parse(event.message) as { id?: number; result?: unknown; error?: { message: string } };
      if (message.id === undefined) return;
      const resolve = reader.pending.get(message.id);
      reader.pending.delete(message.id);
      resolve?.(message.error ? new Error(message.error.message) : message.result);
    });
    await cdp.send('Target.setAutoAttach', { autoAttach: true, waitForDebuggerOnStart: false, flatten: false });
    return reader;
  }

  get attached(): boolean {
    return this.sessionId !== undefined;
  }

  private async send(method: string, params: object = {}): Promise<unknown> {
    if (!this.sessionId) throw new Error('no analysis Worker attached to the DevTools session');
    const id = this.nextId++;
    const reply = new Promise<unknown>((resolve) => this.pending.set(id, resolve));
    await this.cdp.send('Target.sendMessageToTarget', {
      sessionId: this.sessionId,
      message: JSON.stringify({ id, method, params }),
    });
    const result = await reply;
    if (result instanceof Error) throw result;
    return result;
  }

  /** The Worker's JavaScript heap after a full GC, bytes. */
  async heapBytes(): Promise<number> {
    await this.send('HeapProfiler.collectGarbage');
    const usage = (await this.send('Runtime.getHeapUsage')) as { usedSize: number };
    return usage.usedSize;
  }
}

/**
 * Streams `totalSeconds` of capture chunks through the AnalysisWorker (the shipped default model unless `sidecarUrl`
 * names another), reading both heaps every `segmentSeconds`; the page must be openRuntimePage's.
 */
export async function runWorkerSoak(
  browser: BrowserContext,
  page: Page,
  options: { sidecarUrl: string; totalSeconds: number; segmentSeconds: number; onSegment?: (line: string) => void },
): Promise<WorkerSoakSummary> {
  const cdp = await browser.newCDPSession(page);
  const reader = await WorkerHeapReader.attach(cdp, 'analysisWorker');
  const started = performance.now();
  await page.evaluate(
    async ({ sidecarUrl, signal }) => {
      const sf = window.speechface;
      const url = new URL(sidecarUrl, location.href).href;
      const worker = await sf.AnalysisWorker.start(undefined, {
        model: { sidecarUrl: url },
        wasmPaths: undefined,
        timeoutSeconds: Infinity,
      });
      // The model's timing from its sidecar: the capture plan needs it, and the page loads no model of its own.
      const model = await sf.loadModel(url, { timeoutSeconds: Infinity });
      const timing = model.timing;
      await model.dispose();
      const plan = sf.captureChunkPlan(timing);
      const rate = timing.sampleRateHz;
      const channel = new MessageChannel();
      const state = {
        frames: 0,
        chunks: 0,
        sentSamples: 0,
        openInBursts: 0,
        maxJawInSilence: -Infinity,
        period: Math.round(signal.burstPeriodSeconds * rate),
        from: Math.round(signal.burstOffsetSeconds * rate),
        to: Math.round((signal.burstOffsetSeconds + signal.burstSeconds) * rate),
      };
      const job = worker.live(channel.port2, sf.DEFAULT_SPEECH_ACTIVITY, (reply) => {
        if (reply.kind !== 'frames') return;
        for (const frame of reply.frames) {
          state.frames += 1;
          const jaw = frame.values[3]!;
          // Where the frame's centre lies in the burst period (frame.time: s from capture start, 0 here).
          const inPeriod = Math.round(frame.time * rate) % state.period;
          const margin = Math.round(0.1 * rate); // the model's smoothing and look-ahead near the edges
          if (inPeriod > state.from + margin && inPeriod < state.to - margin && jaw > 200) state.openInBursts += 1;
          if (inPeriod > state.to + 2 * margin || inPeriod < state.from - margin)
            state.maxJawInSilence = Math.max(state.maxJawInSilence, jaw);
        }
      });
      /** Sends `seconds` more audio as capture chunks, then waits until the Worker returned their frames. */
      const advance = async (seconds: number) => {
        const end = state.sentSamples + Math.round(seconds * rate);
        const halfWave = rate / 1000;
        while (state.sentSamples + sf.planChunkSamples(plan, state.chunks) <= end) {
          const samples = new Float32Array(sf.planChunkSamples(plan, state.chunks));
          for (let i = 0; i < samples.length; i += 1) {
            const inPeriod = (state.sentSamples + i) % state.period;
            samples[i] =
              inPeriod >= state.from && inPeriod < state.to
                ? Math.floor((inPeriod - state.from) / halfWave) % 2
                  ? -0.5
                  : 0.5
                : 0;
          }
          const message = {
            kind: 'audio',
            samples,
            firstSample: state.sentSamples,
            captureStartTime: 0,
            postedAtTime: 0,
          };
          const length = samples.length; // 0 once transferred
          channel.port1.postMessage(message, [samples.buffer]);
          state.sentSamples += length;
          state.chunks += 1;
        }
        // Until the Worker has returned a frame for every chunk, or returned none for 15 s (a stall: reported).
        let seen = state.frames;
        let lastChange = performance.now();
        while (state.frames < state.chunks && performance.now() - lastChange < 15_000) {
          await new Promise((resolve) => setTimeout(resolve, 20));
          if (state.frames !== seen) [seen, lastChange] = [state.frames, performance.now()];
        }
        return { audioSeconds: state.sentSamples / rate, frames: state.frames, chunks: state.chunks };
      };
      const finish = () => {
        job.stop();
        worker.terminate();
        channel.port1.close();
        return { ...state, bursts: Math.floor(state.sentSamples / state.period) };
      };
      (window as unknown as { workerSoak: unknown }).workerSoak = { advance, finish };
    },
    { sidecarUrl: options.sidecarUrl, signal: SOAK_SIGNAL },
  );
  type Soak = { advance(seconds: number): Promise<{ audioSeconds: number; frames: number; chunks: number }> };
  const samples: [number, number, number][] = [];
  let audioSeconds = 0;
  while (audioSeconds < options.totalSeconds - 1e-6) {
    const step = Math.min(options.segmentSeconds, options.totalSeconds - audioSeconds);
    const progress = await page.evaluate(
      (seconds) => (window as unknown as { workerSoak: Soak }).workerSoak.advance(seconds),
      step,
    );
    if (progress.audioSeconds === audioSeconds) break; // less than one chunk was left
    audioSeconds = progress.audioSeconds;
    if (!reader.attached) throw new Error('the analysis Worker never attached to the DevTools session');
    const workerMB = (await reader.heapBytes()) / MB;
    const pageMB = (await measureHeap(cdp)).javaScriptBytes / MB;
    samples.push([audioSeconds, workerMB, pageMB]);
    options.onSegment?.(
      `${audioSeconds.toFixed(0)} s of audio: Worker heap ${workerMB.toFixed(2)} MB, page heap ${pageMB.toFixed(2)} MB, ` +
        `${progress.frames}/${progress.chunks} frames, ${((performance.now() - started) / 1000).toFixed(0)} s`,
    );
  }
  const end = await page.evaluate(() => {
    const soak = (window as unknown as { workerSoak: { finish(): unknown } }).workerSoak;
    delete (window as unknown as { workerSoak?: unknown }).workerSoak;
    return soak.finish() as {
      frames: number;
      chunks: number;
      openInBursts: number;
      maxJawInSilence: number;
      bursts: number;
    };
  });
  const wallSeconds = (performance.now() - started) / 1000;
  await cdp.detach();
  const workerMB = samples.map((sample) => sample[1]);
  return {
    audioSeconds,
    wallSeconds,
    frames: end.frames,
    expectedFrames: end.chunks,
    openInBursts: end.openInBursts,
    bursts: end.bursts,
    maxJawInSilence: end.maxJawInSilence,
    workerHeapStartMB: workerMB[0]!,
    workerHeapEndMB: workerMB[workerMB.length - 1]!,
    workerHeapMaxMB: Math.max(...workerMB),
    pageHeapStartMB: samples[0]![2],
    pageHeapEndMB: samples[samples.length - 1]![2],
    heapSamples: samples,
  };
}

/**
 * One line of figures for a log or the README; `withJaw`: the burst and silence counts too (they mean something for
 * the energy→jaw test model only).
 */
export function describeWorkerSoak(summary: WorkerSoakSummary, withJaw = true): string {
  return (
    `${(summary.audioSeconds / 60).toFixed(1)} min of capture chunks through the analysis Worker in ` +
    `${summary.wallSeconds.toFixed(0)} s (${(summary.audioSeconds / summary.wallSeconds).toFixed(0)}× real time); ` +
    `Worker heap ${summary.workerHeapStartMB.toFixed(2)} → ${summary.workerHeapEndMB.toFixed(2)} MB ` +
    `(max ${summary.workerHeapMaxMB.toFixed(2)}), page heap ${summary.pageHeapStartMB.toFixed(2)} → ` +
    `${summary.pageHeapEndMB.toFixed(2)} MB; ${summary.frames} of ${summary.expectedFrames} frames` +
    (withJaw
      ? `, ${summary.openInBursts} open frames in ${summary.bursts} bursts, jaw in silence ≤ ${summary.maxJawInSilence.toFixed(1)}`
      : '')
  );
}
