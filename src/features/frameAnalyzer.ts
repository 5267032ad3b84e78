/**
 * The features of one frame, composed from the pure DSP functions in the order of config.py `feature_names`
 * (a port of `training/speechface_training/features/extractor.py`, one frame at a time):
 *   lpcc    pre-emphasis → Hamming → autocorrelation → Levinson–Durbin → cepstra
 *   logmel  pre-emphasis → Hamming → power spectrum → mel triangles → dB
 *   rplp    Hamming → power spectrum → Bark bands → ln → RASTA → loudness → power law → LPC → cepstra
 *   f0      the frame and ceil(fs/minHz) + 1 earlier samples → YIN → log2(F0 / ref) or unvoicedValue
 *   voicing YIN periodicity
 *   energy  10·log10(mean square of the raw frame), dBFS
 * Tables and scratch buffers are built once; `analyze` allocates nothing.
 */
import { logEnergyDb } from './energy.ts';
import { type FeatureConfig, featureDimension, maxYinLag, minYinLag, pitchHistorySamples } from './featureConfig.ts';
import { SpeechFaceError } from '../errors.ts';
import { RealFft } from './fft.ts';
import { filterbankSupport } from './filterbankSupport.ts';
import { autocorrelation, levinsonDurbin } from './levinsonDurbin.ts';
import { lpcToCepstrum } from './lpcCepstrum.ts';
import { logMelDb, melFilterbank } from './melBands.ts';
import { powerSpectrum, windowEnergy } from './powerSpectrum.ts';
import { type RastaState, RastaPlpAnalyzer } from './rastaPlp.ts';
import { hammingWindow } from './windows.ts';
import { f0Feature, YinDifference, yinPick } from './yinPitch.ts';

export class FrameAnalyzer {
  readonly config: FeatureConfig;
  readonly dimension: number;
  /** Samples before a frame's start that `analyze` reads (YIN's lags; pre-emphasis needs 1). */
  readonly historySamples: number;
  private readonly window: Float64Array;
  private readonly windowEnergy: number;
  private readonly fft: RealFft;
  private readonly rastaPlp: RastaPlpAnalyzer | null;
  private readonly melWeights: Float64Array | null;
  private readonly melSupport: Uint32Array | null;
  private readonly minLag: number;
  private readonly maxLag: number;
  private readonly yinDifference: YinDifference;
  // Scratch, [window], [fftSize/2 + 1], [order + 1], [maxLag + 2], [count].
  private readonly emphasized: Float64Array;
  private readonly windowed: Float64Array;
  private readonly power: Float64Array;
  private readonly lpcR: Float64Array;
  private readonly lpcA: Float64Array;
  private readonly lpcScratch: Float64Array;
  private readonly cepstra: Float64Array;
  private readonly yin: Float64Array;

  constructor(config: FeatureConfig) {
    this.config = config;
    this.dimension = featureDimension(config);
    this.historySamples = pitchHistorySamples(config);
    const windowLength = config.windowLengthSamples;
    this.window = hammingWindow(windowLength);
    this.windowEnergy = windowEnergy(this.window);
    this.fft = new RealFft(config.fftSize);
    this.rastaPlp = config.rastaPlp ? new RastaPlpAnalyzer(config.rastaPlp, config.fftSize, config.sampleRateHz) : null;
    this.melWeights = config.mel ? melFilterbank(config.mel, config.fftSize, config.sampleRateHz) : null;
    this.melSupport = config.mel && this.melWeights ? filterbankSupport(this.melWeights, config.mel.bandCount) : null;
    this.minLag = minYinLag(config);
    this.maxLag = maxYinLag(config);
    this.yinDifference = new YinDifference(windowLength, this.maxLag);
    const lpcOrder = config.lpc?.order ?? 0;
    this.emphasized = new Float64Array(windowLength);
    this.windowed = new Float64Array(windowLength);
    this.power = new Float64Array(config.fftSize / 2 + 1);
    this.lpcR = new Float64Array(lpcOrder + 1);
    this.lpcA = new Float64Array(lpcOrder + 1);
    this.lpcScratch = new Float64Array(lpcOrder + 1);
    this.cepstra = new Float64Array(Math.max(config.lpc?.cepstrumCount ?? 0, config.rastaPlp?.cepstrumCount ?? 0));
    this.yin = new Float64Array(this.maxLag + 2);
  }

  /**
   * The features of the frame whose samples are `historyFrame[historySamples ..]` ([historySamples + window];
   * zeros stand for samples before the signal start) into `out[offset .. offset + dimension)`. `rasta` carries
   * the RASTA filter from the previous frame of the same signal.
   */
  analyze(historyFrame: Float64Array, rasta: RastaState, out: Float32Array, offset: number): void {
    const { config, window, historySamples } = this;
    const windowLength = config.windowLengthSamples;
    let column = offset;
    const energyDb = logEnergyDb(historyFrame, historySamples, windowLength, config.energy.floorDb);

    if (config.lpc || config.mel) {
      // Pre-emphasis of the whole signal, y[n] = x[n] − α·x[n−1] (x[−1] = 0), seen through this frame.
      for (let j = 0; j < windowLength; j++) {
        const current = historyFrame[historySamples + j] ?? 0;
        const previous = historyFrame[historySamples + j - 1] ?? 0;
        this.emphasized[j] = (current - config.preEmphasis * previous) * (window[j] ?? 0);
      }
      if (config.lpc) {
        const { order, cepstrumCount, autocorrelationFloor } = config.lpc;
        autocorrelation(this.emphasized, order, this.lpcR);
        const { coefficients } = levinsonDurbin(this.lpcR, order, autocorrelationFloor, this.lpcA, this.lpcScratch);
        lpcToCepstrum(coefficients, cepstrumCount, this.cepstra);
        for (let n = 0; n < cepstrumCount; n++) out[column++] = this.cepstra[n] ?? 0;
      }
      if (config.mel && this.melWeights && this.melSupport) {
        powerSpectrum(this.emphasized, this.fft, this.windowEnergy, this.power);
        logMelDb(this.power, this.melWeights, config.mel, out, column, this.melSupport);
        column += config.mel.bandCount;
      }
    }
    if (config.rastaPlp && this.rastaPlp) {
      for (let j = 0; j < windowLength; j++)
        this.windowed[j] = (historyFrame[historySamples + j] ?? 0) * (window[j] ?? 0);
      powerSpectrum(this.windowed, this.fft, this.windowEnergy, this.power);
      this.rastaPlp.cepstra(this.power, rasta, this.cepstra);
      for (let n = 0; n < config.rastaPlp.cepstrumCount; n++) out[column++] = this.cepstra[n] ?? 0;
    }
    this.yinDifference.normalizedDifference(historyFrame, this.yin);
    const estimate = yinPick(this.yin, energyDb, config.pitch, config.sampleRateHz, this.minLag, this.maxLag);
    out[column++] = f0Feature(estimate, config.pitch);
    if (config.pitch.includeVoicing) out[column++] = estimate.periodicity;
    out[column++] = energyDb;

    for (let c = offset; c < column; c++) {
      // A bug, never an input problem: fail loudly rather than put NaN on a face.
      if (!Number.isFinite(out[c])) {
        throw new SpeechFaceError('NON_FINITE_FEATURES', `feature ${c - offset} of a frame is ${out[c]}`);
      }
    }
  }
}
