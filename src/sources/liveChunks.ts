// One live capture's analysis, chunk by chunk, as the capture worklet posts them: the FAP stream starts on the
// capture clock at the first chunk, features are computed at once, inference in order. The same code runs in the
// analysis worker and, where there is none, on the main thread.
import type { CaptureMessage } from '../audio/captureProtocol.ts';
import { SpeechActivityDetector, type SpeechActivityOptions, type SpeechEvent } from '../audio/speechActivity.ts';
import { createFapStream } from '../inference/analyzeAudio.ts';
import type { ModelFrame } from '../inference/fapStream.ts';
import type { LoadedModel } from '../inference/loadModel.ts';

export interface AnalysedChunk {
  /** The frames this chunk completed, once inference has run. */
  frames: Promise<ModelFrame[]>;
  /** Speech transitions in this chunk, on the capture clock. */
  speechEvents: SpeechEvent[];
}

/** The analyser of one live capture: call it with each CaptureMessage in order. Throws what the feature code throws. */
export function liveChunkAnalyser(
  model: LoadedModel,
  speech: SpeechActivityOptions,
): (message: CaptureMessage) => AnalysedChunk {
  const stream = createFapStream(model);
  const activity = new SpeechActivityDetector(model.timing.sampleRateHz, speech);
  let started = false;
  return (message) => {
    if (!started) {
      // Sample 0 of the stream is this message's first sample: chunks posted before the port reached its reader
      // (a worker) may not have arrived, and the clock must not shift by what was missed.
      stream.reset(message.captureStartTime + message.firstSample / model.timing.sampleRateHz);
      started = true;
    }
    const frames = stream.push(message.samples); // features now, synchronously; inference in order
    const speechEvents = activity.push(message.samples, stream.startTime);
    return { frames, speechEvents };
  };
}
