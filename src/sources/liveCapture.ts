// A live input (microphone, MediaStream, media element) through the capture AudioWorklet into the FAP stream.
// The audio thread captures, resamples and frames; features and the model run on chunks of one output frame each
// (captureChunkPlan.ts: each ends where its frame becomes complete) in the analysis worker, fed by the worklet
// directly (or on the main thread where there is no worker); the main thread
// takes in the frames and measures how late each one is.
import { CAPTURE_PROCESSOR_NAME, type CaptureMessage, type CaptureProcessorOptions } from '../audio/captureProtocol.ts';
import { checkResamplerRate, resamplerLatencySeconds } from '../audio/resample/resamplerDesign.ts';
import { SpeechFaceError } from '../errors.ts';
import type { LoadedModel, ModelInfo } from '../inference/loadModel.ts';
import { DEFAULT_LOAD_TIMEOUT_SECONDS, withTimeout } from '../inference/withTimeout.ts';
import type { AnalysisWorker } from './analysisWorkerClient.ts';
import type { SourceWiring } from './connection.ts';
import { captureChunkPlan } from './captureChunkPlan.ts';
import type { AnalysedChunk } from './liveChunks.ts';

const loadedWorklets = new WeakMap<BaseAudioContext, Map<string, Promise<void>>>();

/** Adds the capture worklet module to `context` once per URL; a module that does not arrive in time fails. */
export function loadCaptureWorklet(
  context: BaseAudioContext,
  url: string,
  timeoutSeconds = DEFAULT_LOAD_TIMEOUT_SECONDS,
): Promise<void> {
  let byUrl = loadedWorklets.get(context);
  if (!byUrl) loadedWorklets.set(context, (byUrl = new Map()));
  let loading = byUrl.get(url);
  if (!loading) {
    const added = withTimeout(
      context.audioWorklet.addModule(url),
      timeoutSeconds,
      () => new Error(`it did not arrive within ${timeoutSeconds} s`),
    );
    loading = added.catch((error: unknown) => {
      byUrl.delete(url);
      throw new SpeechFaceError(
        'INVALID_OPTIONS',
        `the capture worklet ${url} failed to load (${String(error)}); check options.workletUrl`,
        { cause: error },
      );
    });
    byUrl.set(url, loading);
  }
  return loading;
}

/** Seconds from a capture message's posting to its frames beyond which they do not count in the measured delay. */
const MAX_CHUNK_WAIT_SECONDS = 0.25;

/**
 * Seconds between a sound at the input and the earliest moment its FAP frame can exist, before processing: the
 * model's look-ahead, the resampler's delay and one render quantum (the worklet's chunks end where frames complete,
 * so framing adds no wait of its own).
 */
export function liveAlgorithmicSeconds(model: ModelInfo, contextRateHz: number): number {
  const resamplerSeconds = resamplerLatencySeconds(contextRateHz, model.timing.sampleRateHz);
  const quantumSeconds = 128 / contextRateHz;
  return model.sidecar.lookaheadSeconds + resamplerSeconds + quantumSeconds;
}

export class LiveCapture {
  private constructor(
    private readonly node: AudioWorkletNode,
    private readonly keepAlive: GainNode,
    private readonly input: AudioNode,
    private readonly stopAnalysis: () => void,
  ) {}

  /**
   * Captures `input` (a node of `wiring.context`) through the worklet into the model's FAP stream: in the analysis
   * worker when the wiring has one (the worklet's port goes to it), else on the main thread.
   */
  static async start(input: AudioNode, wiring: SourceWiring): Promise<LiveCapture> {
    const { context, model } = wiring;
    // The worklet resamples from the context's rate (fixed for the context's life; the browser resamples every
    // input to it): refuse a rate it cannot take here, where the error reaches the caller, not inside the worklet.
    checkResamplerRate('the AudioContext sample rate', context.sampleRate);
    await loadCaptureWorklet(context, wiring.workletUrl, wiring.loadTimeoutSeconds);
    const analysis = await wiring.analysis?.();
    const mainThread = analysis
      ? undefined
      : { ...(await import('./mainThreadAnalysis.ts')), model: await wiring.mainThreadModel() };
    const processorOptions: CaptureProcessorOptions = {
      targetRateHz: model.timing.sampleRateHz,
      ...captureChunkPlan(model.timing),
    };
    const node = new AudioWorkletNode(context, CAPTURE_PROCESSOR_NAME, {
      numberOfInputs: 1,
      numberOfOutputs: 1,
      outputChannelCount: [1],
      processorOptions,
    });
    // The worklet writes silence; routing it to the destination keeps the graph pulling it in every browser.
    const keepAlive = context.createGain();
    keepAlive.gain.value = 0;
    node.connect(keepAlive).connect(context.destination);
    const stopAnalysis = analysis
      ? analyseInWorker(node.port, analysis, wiring)
      : analyseOnMainThread(node, wiring, mainThread!.liveChunkAnalyser, mainThread!.model);
    input.connect(node);
    return new LiveCapture(node, keepAlive, input, stopAnalysis);
  }

  stop(): void {
    this.stopAnalysis();
    try {
      this.input.disconnect(this.node);
    } catch {
      // already disconnected
    }
    this.node.disconnect();
    this.keepAlive.disconnect();
  }
}

/**
 * The chunks posted on `port` (the worklet's, or a track's: trackCapture.ts) go straight to the analysis worker (the
 * port is transferred to it); the main thread only takes in the frames it posts and measures how late they are.
 * Returns what stops it.
 */
export function analyseInWorker(port: MessagePort, analysis: AnalysisWorker, wiring: SourceWiring): () => void {
  const { context, sink } = wiring;
  const job = analysis.live(port, wiring.speech, (reply) => {
    if (reply.kind === 'error') {
      sink.reportError(new SpeechFaceError(reply.code, reply.problem));
      return;
    }
    sink.addSpeechEvents(reply.speechEvents);
    const newest = reply.frames[reply.frames.length - 1];
    if (!newest) return;
    sink.addFrames(reply.frames);
    // As on the main thread (below): frames of a chunk posted long ago (a stalled page) do not count in the delay.
    const counts = context.currentTime - reply.postedAtTime <= MAX_CHUNK_WAIT_SECONDS;
    sink.reportTiming(reply.processingSeconds, counts ? context.currentTime - newest.time : undefined);
  });
  return () => job.stop();
}

/** Where there is no worker: features and inference on the main thread, per worklet chunk. Returns what stops it. */
function analyseOnMainThread(
  node: AudioWorkletNode,
  wiring: SourceWiring,
  liveChunkAnalyser: typeof import('./liveChunks.ts').liveChunkAnalyser,
  model: LoadedModel,
): () => void {
  const { context, sink } = wiring;
  const analyse = liveChunkAnalyser(model, wiring.speech);
  node.port.onmessage = (event: MessageEvent<CaptureMessage>) => {
    const message = event.data;
    const arrivedAt = performance.now();
    const postedAt = message.kind === 'audio' ? message.postedAtTime : context.currentTime;
    let chunk: AnalysedChunk;
    try {
      chunk = analyse(message);
    } catch (error) {
      sink.reportError(error);
      return;
    }
    sink.addSpeechEvents(chunk.speechEvents);
    chunk.frames.then(
      (frames) => {
        sink.addFrames(frames);
        const newest = frames[frames.length - 1];
        // Frames that came out long after their chunk was posted (a frozen or stalled page, and the backlog it
        // left) say nothing about the live path's delay: counting them would show the face seconds behind the
        // voice long after the page runs again. They are shown late or skipped instead.
        const counts = newest && context.currentTime - postedAt <= MAX_CHUNK_WAIT_SECONDS;
        sink.reportTiming(
          (performance.now() - arrivedAt) / 1000,
          counts ? context.currentTime - newest.time : undefined,
        );
      },
      (error: unknown) => sink.reportError(error),
    );
  };
  return () => {
    node.port.onmessage = null;
    node.port.close();
  };
}
