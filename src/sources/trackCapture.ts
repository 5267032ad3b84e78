// The live capture of a MediaStream's audio track without an AudioWorklet, where the browser has
// MediaStreamTrackProcessor (Chromium) and the analysis runs in the Worker: the processor's stream of AudioData
// frames is transferred to the Worker, which reads, resamples and chunks it there (trackFrameCapture.ts), so the
// audio thread has no worklet to wake every render quantum and the main thread does nothing per chunk. Elsewhere
// (Firefox, Safari, `analysisThread: 'main'`, `liveCapture: 'worklet'`) the capture worklet runs (liveCapture.ts).
import { checkResamplerRate, resamplerLatencySeconds } from '../audio/resample/resamplerDesign.ts';
import type { ModelInfo } from '../inference/loadModel.ts';
import type { AnalysisWorker } from './analysisWorkerClient.ts';
import { captureChunkPlan } from './captureChunkPlan.ts';
import type { SourceWiring } from './connection.ts';
import { analyseInWorker } from './liveCapture.ts';
import type { TrackClockChange, TrackFramesStart } from './trackFrameCapture.ts';
import { TRACK_WAKE_AFTER_MS } from './trackFrameTiming.ts';

/** Chromium's MediaStreamTrackProcessor (mediacapture-transform), which TypeScript's DOM library does not describe. */
interface TrackProcessor {
  readonly readable: ReadableStream<AudioData>;
}
type TrackProcessorConstructor = new (init: { track: MediaStreamTrack; maxBufferSize?: number }) => TrackProcessor;

/**
 * AudioData frames the processor keeps while the Worker sleeps or lags, before it drops the oldest: 1 s of Chromium's
 * 10 ms frames (the Worker takes them every output frame, 40 ms; the rest covers a stalled Worker).
 */
const MAX_BUFFERED_FRAMES = 100;

/** How often the Worker's map of the context's clock is renewed while it runs, ms (see `start`). */
const CLOCK_RESYNC_MS = 1000;

function trackProcessor(): TrackProcessorConstructor | undefined {
  const candidate = (globalThis as { MediaStreamTrackProcessor?: unknown }).MediaStreamTrackProcessor;
  return typeof candidate === 'function' && typeof globalThis.AudioData === 'function'
    ? (candidate as TrackProcessorConstructor)
    : undefined;
}

/** Whether this browser can capture a track in the Worker (MediaStreamTrackProcessor on the page, AudioData). */
export function trackCaptureAvailable(): boolean {
  return trackProcessor() !== undefined;
}

/** The AudioContext's clock now, as the Worker maps its own clock onto it. */
function clockOf(context: BaseAudioContext): TrackFramesStart['clock'] {
  return { contextTime: context.currentTime, epochMs: performance.timeOrigin + performance.now() };
}

/**
 * Seconds between a sound at the track and the earliest moment its FAP frame can exist, before processing, where the
 * track is read in the Worker: the model's look-ahead, the resampler's delay (from the track's rate) and the Worker's
 * wake margin (it reads the completing frame that long after it is due). A floor: the sample that completes a chunk
 * also waits for the rest of its 10 ms AudioData frame, 0-10 ms depending on where the model's frames fall in the
 * track's, which is not counted. liveAlgorithmicSeconds is the worklet's figure.
 */
export function trackAlgorithmicSeconds(model: ModelInfo, trackRateHz: number): number {
  const resamplerSeconds = resamplerLatencySeconds(trackRateHz, model.timing.sampleRateHz);
  return model.sidecar.lookaheadSeconds + resamplerSeconds + TRACK_WAKE_AFTER_MS / 1000;
}

export class TrackCapture {
  private constructor(
    private readonly stopCapture: () => void,
    /** trackAlgorithmicSeconds at the track's rate (the context's where its settings do not say), s. */
    readonly algorithmicSeconds: number,
  ) {}

  /**
   * Captures `stream`'s first audio track in `analysis` (the Worker), or returns undefined where the browser cannot
   * (no MediaStreamTrackProcessor, or its stream does not transfer): the caller then runs the worklet.
   */
  static start(stream: MediaStream, wiring: SourceWiring, analysis: AnalysisWorker): TrackCapture | undefined {
    const Processor = trackProcessor();
    const track = stream.getAudioTracks()[0];
    if (!Processor || !track) return undefined;
    // A rate the resampler cannot take fails here, at connect; a track whose settings do not say is checked in the
    // Worker at its first frame (an 'error' event of the same code).
    const rateHz = track.getSettings().sampleRate;
    if (rateHz !== undefined) checkResamplerRate("the audio track's sample rate", rateHz);
    const { context, model } = wiring;
    const channel = new MessageChannel();
    let start: TrackFramesStart;
    try {
      const { readable } = new Processor({ track, maxBufferSize: MAX_BUFFERED_FRAMES });
      start = {
        kind: 'track-frames',
        readable,
        targetRateHz: model.timing.sampleRateHz,
        ...captureChunkPlan(model.timing),
        clock: clockOf(context),
      };
      channel.port1.postMessage(start, [readable as unknown as Transferable]);
    } catch {
      // A processor that takes no audio track, or a stream that does not transfer (DataCloneError).
      channel.port1.close();
      return undefined;
    }
    const stopAnalysis = analyseInWorker(channel.port2, analysis, wiring);
    // While the context does not run, its clock stands still: the Worker drops frames, as the worklet gets none.
    const onStateChange = (): void => {
      const change: TrackClockChange = {
        kind: 'track-clock',
        running: context.state === 'running',
        clock: clockOf(context),
      };
      channel.port1.postMessage(change);
    };
    context.addEventListener('statechange', onStateChange);
    if (context.state !== 'running') onStateChange();
    // The Worker maps its own clock onto the context's; the context's clock follows the audio output, not the wall
    // clock (a starved or fake output runs slow), so the mapping is renewed each second: stamps stay on the context's
    // clock, and a frame that would then be stamped before it was captured has its first samples dropped.
    const resync = setInterval(() => {
      if (context.state === 'running') onStateChange();
    }, CLOCK_RESYNC_MS);
    return new TrackCapture(
      () => {
        clearInterval(resync);
        context.removeEventListener('statechange', onStateChange);
        stopAnalysis();
        channel.port1.close();
      },
      trackAlgorithmicSeconds(model, rateHz ?? context.sampleRate),
    );
  }

  stop(): void {
    this.stopCapture();
  }
}

/**
 * The track capture of `stream` where `wiring` allows it (`liveCapture` 'auto', the analysis in the Worker) and the
 * browser can, else undefined (the caller runs the capture worklet).
 */
export async function startTrackCapture(stream: MediaStream, wiring: SourceWiring): Promise<TrackCapture | undefined> {
  if ((wiring.liveCapture ?? 'auto') !== 'auto' || !wiring.analysis || !trackCaptureAvailable()) return undefined;
  const analysis = await wiring.analysis();
  return analysis && TrackCapture.start(stream, wiring, analysis);
}
