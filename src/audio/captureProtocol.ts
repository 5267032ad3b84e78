// Messages between the capture AudioWorklet and its reader (the analysis Worker, or the main thread). Audio travels
// as copies: each message carries its own Float32Array (structured clone), so the reader owns what it gets and
// nothing comes back; the audio thread reuses one preallocated chunk buffer and allocates nothing per block.

export const CAPTURE_PROCESSOR_NAME = 'speechface-capture';

export interface CaptureProcessorOptions {
  /** The model's sample rate, Hz: the worklet resamples the context's rate to it. */
  targetRateHz: number;
  /**
   * Target-rate samples per message, in order: message k holds `chunkSamples[k]`; after the last entry the entries
   * from `repeatFrom` on repeat. The reader sets them so that each chunk ends where the model's next output frame
   * becomes complete (one message per output frame, none waiting for samples that complete nothing).
   */
  chunkSamples: number[];
  /** Index into `chunkSamples` of the entry the plan repeats from, once it has run out. */
  repeatFrom: number;
}

export type CaptureMessage =
  | {
      kind: 'audio';
      /** Mono samples at the target rate, `[chunkSamples[k]]`; a copy the reader keeps. */
      samples: Float32Array;
      /** Index of `samples[0]` since capture started, target-rate samples. */
      firstSample: number;
      /** AudioContext time (s) at which the first captured input sample was rendered: sample 0's time. */
      captureStartTime: number;
      /** AudioContext time (s) when this message was posted. */
      postedAtTime: number;
    }
  | { kind: 'flushed'; samples: Float32Array; firstSample: number; captureStartTime: number };

export type CaptureCommand =
  /** Posts what is buffered (a short last chunk, with the resampler's tail) and starts a new capture. */
  { kind: 'flush' };
