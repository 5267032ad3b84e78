// Messages between the capture AudioWorklet and the main thread. Audio travels in transferred Float32Arrays
// from a fixed pool: the main thread sends each buffer back when done, so the audio thread never allocates.

export const CAPTURE_PROCESSOR_NAME = 'speechface-capture';

export interface CaptureProcessorOptions {
  /** The model's sample rate, Hz: the worklet resamples the context's rate to it. */
  targetRateHz: number;
  /** Samples per message at the target rate (the framing delay: chunkSamples / targetRateHz seconds). */
  chunkSamples: number;
  /** Buffers in the pool; more than in flight at once (a few). */
  poolSize: number;
}

export type CaptureMessage =
  | {
      kind: 'audio';
      /** `[chunkSamples]` mono samples at the target rate; transferred, send it back with a 'recycle'. */
      samples: Float32Array;
      /** Index of `samples[0]` since capture started, target-rate samples. */
      firstSample: number;
      /** AudioContext time (s) at which the first captured input sample was rendered: sample 0's time. */
      captureStartTime: number;
      /** AudioContext time (s) when this message was posted. */
      postedAtTime: number;
      /** Buffers the worklet had to allocate because the pool was empty (0 in a healthy run). */
      poolMisses: number;
    }
  | { kind: 'flushed'; samples: Float32Array; firstSample: number; captureStartTime: number };

export type CaptureCommand =
  | { kind: 'recycle'; buffer: Float32Array }
  /** Posts what is buffered (a short last chunk, with the resampler's tail) and starts a new capture. */
  | { kind: 'flush' };
