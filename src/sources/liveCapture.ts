// A live input (microphone, MediaStream, media element) through the capture AudioWorklet into the FAP stream.
// The audio thread captures, resamples and frames; the main thread extracts features and runs the model on
// chunks of about 10 ms, and measures how late each frame is.
import {
  CAPTURE_PROCESSOR_NAME,
  type CaptureCommand,
  type CaptureMessage,
  type CaptureProcessorOptions,
} from '../audio/captureProtocol.ts';
import { checkResamplerRate } from '../audio/resample/resamplerDesign.ts';
import { StreamingResampler } from '../audio/resample/StreamingResampler.ts';
import { SpeechActivityDetector } from '../audio/speechActivity.ts';
import { SpeechFaceError } from '../errors.ts';
import { createFapStream } from '../inference/analyzeAudio.ts';
import type { LoadedModel } from '../inference/loadModel.ts';
import { DEFAULT_LOAD_TIMEOUT_SECONDS, withTimeout } from '../inference/withTimeout.ts';
import type { SourceWiring } from './connection.ts';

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

/** Samples per worklet message at the model's rate: whole hops, about 10 ms. */
export function captureChunkSamples(model: LoadedModel): number {
  const { hopSamples, sampleRateHz } = model.timing;
  return hopSamples * Math.max(1, Math.round((0.01 * sampleRateHz) / hopSamples));
}

/** Seconds between a sound at the input and the earliest moment its FAP frame can exist, before processing. */
export function liveAlgorithmicSeconds(model: LoadedModel, contextRateHz: number): number {
  const resampler = new StreamingResampler(contextRateHz, model.timing.sampleRateHz);
  const chunkSeconds = captureChunkSamples(model) / model.timing.sampleRateHz;
  const quantumSeconds = 128 / contextRateHz;
  return model.sidecar.lookaheadSeconds + resampler.latencySeconds + chunkSeconds + quantumSeconds;
}

export class LiveCapture {
  private constructor(
    private readonly node: AudioWorkletNode,
    private readonly keepAlive: GainNode,
    private readonly input: AudioNode,
  ) {}

  /** Captures `input` (a node of `wiring.context`) through the worklet into the model's FAP stream. */
  static async start(input: AudioNode, wiring: SourceWiring): Promise<LiveCapture> {
    const { context, model, sink, speech } = wiring;
    // The worklet resamples from the context's rate (fixed for the context's life; the browser resamples every
    // input to it): refuse a rate it cannot take here, where the error reaches the caller, not inside the worklet.
    checkResamplerRate('the AudioContext sample rate', context.sampleRate);
    await loadCaptureWorklet(context, wiring.workletUrl, wiring.loadTimeoutSeconds);
    const processorOptions: CaptureProcessorOptions = {
      targetRateHz: model.timing.sampleRateHz,
      chunkSamples: captureChunkSamples(model),
      poolSize: 16,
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

    const stream = createFapStream(model);
    const activity = new SpeechActivityDetector(model.timing.sampleRateHz, speech);
    let started = false;
    node.port.onmessage = (event: MessageEvent<CaptureMessage>) => {
      const message = event.data;
      if (!started) {
        stream.reset(message.captureStartTime);
        started = true;
      }
      const arrivedAt = performance.now();
      const postedAt = message.kind === 'audio' ? message.postedAtTime : context.currentTime;
      let pending;
      try {
        pending = stream.push(message.samples); // features are computed now, synchronously
        sink.addSpeechEvents(activity.push(message.samples, stream.startTime));
      } catch (error) {
        sink.reportError(error);
        return;
      }
      if (message.kind === 'audio') {
        const command: CaptureCommand = { kind: 'recycle', buffer: message.samples };
        node.port.postMessage(command, [message.samples.buffer]);
      }
      pending.then(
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
    input.connect(node);
    return new LiveCapture(node, keepAlive, input);
  }

  stop(): void {
    this.node.port.onmessage = null;
    try {
      this.input.disconnect(this.node);
    } catch {
      // already disconnected
    }
    this.node.disconnect();
    this.keepAlive.disconnect();
    this.node.port.close();
  }
}
