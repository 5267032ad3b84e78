import { checkSamples } from './checkSamples.ts';
import type { FeatureConfig } from './featureConfig.ts';
import { FrameAnalyzer } from './frameAnalyzer.ts';
import { frameCount } from './framing.ts';
import { createRastaState } from './rastaPlp.ts';

/** Per-frame features: `data` is [frames, dimension] row-major. */
export interface FeatureFrames {
  frames: number;
  dimension: number;
  data: Float32Array;
}

/**
 * Raw (unnormalised) features of a whole signal already at `config.sampleRateHz` (resample first with
 * `resample()` from the audio module): frame i covers samples [i·hop, i·hop + window), no padding
 * (extractor.py `extract_features_at_rate`). Throws `SpeechFaceError` on NaN/∞ samples.
 */
export function computeFeatures(samples: Float32Array, config: FeatureConfig): FeatureFrames {
  checkSamples(samples);
  const analyzer = new FrameAnalyzer(config);
  const { dimension, historySamples } = analyzer;
  const hop = config.hopLengthSamples;
  const windowLength = config.windowLengthSamples;
  const frames = frameCount(samples.length, windowLength, hop);
  const data = new Float32Array(frames * dimension);
  const historyFrame = new Float64Array(historySamples + windowLength);
  const rasta = createRastaState(config.rastaPlp?.bandCount ?? 0);
  for (let frame = 0; frame < frames; frame++) {
    const first = frame * hop - historySamples;
    for (let i = 0; i < historyFrame.length; i++) historyFrame[i] = first + i >= 0 ? (samples[first + i] ?? 0) : 0;
    analyzer.analyze(historyFrame, rasta, data, frame * dimension);
  }
  return { frames, dimension, data };
}
