/**
 * RASTA-PLP cepstra, a line-by-line port of `training/speechface_training/features/rasta_plp.py` (Hermansky 1990;
 * Hermansky & Morgan 1994; stage by stage as rastamat's `rastaplp.m`), float64. Per frame, from the power
 * spectrum of the Hamming-windowed frame (not pre-emphasised):
 *   critical bands → ln → RASTA (causal IIR over frames, state carried) → equal loudness → power law →
 *   edge bands copied → autocorrelation (inverse DFT) → Levinson–Durbin → cepstra → lifter.
 * RASTA's initial state: the log bands were constant at the first frame's values forever and the output 0
 * (the filter's steady state, since the numerator sums to 0): the first output is 0.
 */
import type { RastaPlpConfig } from './featureConfig.ts';
import { bandPower, filterbankSupport } from './filterbankSupport.ts';
import { levinsonDurbin } from './levinsonDurbin.ts';
import { lpcToCepstrum } from './lpcCepstrum.ts';

/** Bark scale of Hermansky/rastamat: z = 6·asinh(f / 600), Hz → Bark. */
export function hzToBark(frequencyHz: number): number {
  return 6 * Math.asinh(frequencyHz / 600);
}

/** f = 600·sinh(z / 6), Bark → Hz. */
export function barkToHz(bark: number): number {
  return 600 * Math.sinh(bark / 6);
}

/**
 * Hermansky's critical-band masking curve ψ(Δ), Δ in Bark: 0 below −1.3, 10^(2.5(Δ + 0.5)) up to −0.5, 1 within
 * ±0.5, 10^(−(Δ − 0.5)) up to 2.5, 0 above.
 */
export function criticalBandCurve(barkOffset: number): number {
  if (barkOffset < -1.3 || barkOffset > 2.5) return 0;
  if (barkOffset < -0.5) return 10 ** (2.5 * (barkOffset + 0.5));
  if (barkOffset >= 0.5) return 10 ** -(barkOffset - 0.5);
  return 1;
}

/** Band centres [bands], Bark, equally spaced from bark(lowHz) to bark(highHz) inclusive (numpy.linspace). */
export function bandCentresBark(config: RastaPlpConfig): Float64Array {
  const start = hzToBark(config.lowHz);
  const stop = hzToBark(config.highHz);
  const step = (stop - start) / (config.bandCount - 1);
  const centres = Float64Array.from({ length: config.bandCount }, (_, i) => i * step + start);
  centres[config.bandCount - 1] = stop;
  return centres;
}

/** Critical-band weights [bands, fftSize/2 + 1] row-major: W[b, k] = ψ(bark(k·fs/fftSize) − z_b). */
export function barkFilterbank(config: RastaPlpConfig, fftSize: number, sampleRateHz: number): Float64Array {
  const bins = fftSize / 2 + 1;
  const centres = bandCentresBark(config);
  const weights = new Float64Array(config.bandCount * bins);
  for (let b = 0; b < config.bandCount; b++) {
    for (let k = 0; k < bins; k++) {
      weights[b * bins + k] = criticalBandCurve(hzToBark((k * sampleRateHz) / fftSize) - (centres[b] ?? 0));
    }
  }
  return weights;
}

/** Hermansky 1990's equal-loudness curve, rastamat's normalisation: (f²/(f²+1.6e5))²·(f²+1.44e6)/(f²+9.61e6). */
export function equalLoudness(frequencyHz: number): number {
  const fSquared = frequencyHz ** 2;
  return ((fSquared / (fSquared + 1.6e5)) ** 2 * (fSquared + 1.44e6)) / (fSquared + 9.61e6);
}

/** RASTA filter state between frames (rasta_plp.py `RastaState`). */
export interface RastaState {
  /** [4, bands]: L[t−1] … L[t−4], newest first, natural-log units. */
  pastInputs: Float64Array;
  /** [bands]: R[t−1]. */
  pastOutput: Float64Array;
  /** False until the first frame sets the steady state. */
  started: boolean;
}

export function createRastaState(bandCount: number): RastaState {
  return { pastInputs: new Float64Array(4 * bandCount), pastOutput: new Float64Array(bandCount), started: false };
}

/**
 * One frame of RASTA: R[t] = Σ_{j=0..4} n_j·L[t−j] + pole·R[t−1], per band. `logBands` [bands] in, `out`
 * [bands]; updates `state`. The first frame of a stream starts from `L[t−j] = L[0]`, `R[−1] = 0`.
 */
export function rastaFilterFrame(
  logBands: Float64Array,
  config: RastaPlpConfig,
  state: RastaState,
  out: Float64Array,
): Float64Array {
  const bands = logBands.length;
  const { pastInputs, pastOutput } = state;
  if (!state.started) {
    for (let j = 0; j < 4; j++) pastInputs.set(logBands, j * bands);
    pastOutput.fill(0);
    state.started = true;
  }
  const numerator = config.rastaNumerator;
  for (let b = 0; b < bands; b++) {
    // Python's sum(): 0 + n0·L[t] + n1·L[t−1] + … in this order.
    let fir = 0 + (numerator[0] ?? 0) * (logBands[b] ?? 0);
    for (let j = 1; j < 5; j++) fir += (numerator[j] ?? 0) * (pastInputs[(j - 1) * bands + b] ?? 0);
    out[b] = fir + config.rastaPole * (pastOutput[b] ?? 0);
  }
  pastInputs.copyWithin(bands, 0, 3 * bands);
  pastInputs.set(logBands, 0);
  pastOutput.set(out);
  return out;
}

/**
 * Cosine weights [maxLag + 1, bands] of `bandsToAutocorrelation`: 1 for m = 0, (−1)^k for m = M − 1,
 * 2·cos(π·k·m/(M − 1)) between.
 */
export function autocorrelationWeights(bandCount: number, maxLag: number): Float64Array {
  const weights = new Float64Array((maxLag + 1) * bandCount);
  for (let k = 0; k <= maxLag; k++) {
    for (let m = 0; m < bandCount; m++) {
      let value = 2 * Math.cos((Math.PI * k * m) / (bandCount - 1));
      if (m === 0) value = 1;
      if (m === bandCount - 1) value = Math.cos(Math.PI * k);
      weights[k * bandCount + m] = value;
    }
  }
  return weights;
}

/**
 * Autocorrelation of the auditory spectrum C [bands] (samples at M points on [0, π]): the inverse DFT of its
 * symmetric extension, r[k] = Σ_m weights[k, m]·C[m] / (2(M − 1)). `out` [maxLag + 1].
 */
export function bandsToAutocorrelation(
  compressed: Float64Array,
  weights: Float64Array,
  out: Float64Array,
): Float64Array {
  const bands = compressed.length;
  for (let k = 0; k < out.length; k++) {
    let sum = 0;
    for (let m = 0; m < bands; m++) sum += (compressed[m] ?? 0) * (weights[k * bands + m] ?? 0);
    out[k] = sum / (2 * (bands - 1));
  }
  return out;
}

/**
 * RASTA-PLP for one configuration: the tables built once, scratch preallocated, one frame per call.
 * `cepstra(power, state, out)` maps the power spectrum [fftSize/2 + 1] to c1..cN [cepstrumCount].
 */
export class RastaPlpAnalyzer {
  readonly config: RastaPlpConfig;
  private readonly filterbank: Float64Array;
  /** [bands, 2]: each critical band's nonzero bins. */
  private readonly support: Uint32Array;
  private readonly loudness: Float64Array;
  private readonly weights: Float64Array;
  private readonly bandLogPower: Float64Array;
  private readonly filtered: Float64Array;
  private readonly r: Float64Array;
  private readonly lpc: Float64Array;
  private readonly lpcScratch: Float64Array;
  private readonly cepstrumScratch: Float64Array;

  constructor(config: RastaPlpConfig, fftSize: number, sampleRateHz: number) {
    this.config = config;
    this.filterbank = barkFilterbank(config, fftSize, sampleRateHz);
    this.support = filterbankSupport(this.filterbank, config.bandCount);
    this.loudness = bandCentresBark(config).map((bark) => equalLoudness(barkToHz(bark)));
    this.weights = autocorrelationWeights(config.bandCount, config.order);
    this.bandLogPower = new Float64Array(config.bandCount);
    this.filtered = new Float64Array(config.bandCount);
    this.r = new Float64Array(config.order + 1);
    this.lpc = new Float64Array(config.order + 1);
    this.lpcScratch = new Float64Array(config.order + 1);
    this.cepstrumScratch = new Float64Array(config.cepstrumCount);
  }

  cepstra(power: Float64Array, state: RastaState, out: Float64Array = new Float64Array(this.config.cepstrumCount)) {
    const { config, filterbank, support, bandLogPower, filtered } = this;
    const bands = config.bandCount;
    for (let b = 0; b < bands; b++) {
      bandLogPower[b] = Math.log(Math.max(bandPower(power, filterbank, support, b), config.logFloor));
    }
    rastaFilterFrame(bandLogPower, config, state, filtered);
    // Equal loudness and the power law, in place.
    for (let b = 0; b < bands; b++) {
      filtered[b] = (Math.exp(filtered[b] ?? 0) * (this.loudness[b] ?? 0)) ** config.compressionExponent;
    }
    filtered[0] = filtered[1] ?? 0;
    filtered[bands - 1] = filtered[bands - 2] ?? 0;
    bandsToAutocorrelation(filtered, this.weights, this.r);
    const { coefficients } = levinsonDurbin(
      this.r,
      config.order,
      config.autocorrelationFloor,
      this.lpc,
      this.lpcScratch,
    );
    lpcToCepstrum(coefficients, config.cepstrumCount, this.cepstrumScratch);
    for (let n = 0; n < config.cepstrumCount; n++) {
      const lifter = config.lifterExponent === 0 ? 1 : (n + 1) ** config.lifterExponent;
      out[n] = (this.cepstrumScratch[n] ?? 0) * lifter;
    }
    return out;
  }
}
