import { kaiserBeta, kaiserOrder, kaiserWindowAt } from './kaiserWindow.ts';
import { SpeechFaceError } from '../../errors.ts';

/**
 * A filter designed to a spec, as fractions of the Nyquist frequency of the lower of the two rates (the
 * output's when downsampling, the input's when upsampling): flat up to `passbandEdge`, at least
 * `stopbandAttenuationDb` down from `stopbandEdge` on, so nothing at or above the output Nyquist frequency
 * aliases back audibly. Kaiser's formulas size the filter.
 */
export interface KaiserResamplerSpec {
  kind: 'kaiser';
  /** Passband edge, fraction of the lower Nyquist frequency (default 0.95: flat to 7600 Hz at 16 kHz). */
  passbandEdge: number;
  /** Stopband edge, fraction of the lower Nyquist frequency (default 1.0: alias-free). */
  stopbandEdge: number;
  /** Stopband attenuation in dB (default 80; the tests hold it to ≥ 60 dB measured). */
  stopbandAttenuationDb: number;
}

/**
 * The filter of scipy.signal.resample_poly with its defaults (what the training package's `resample_to_rate`
 * uses): ratio up/down reduced, firwin(2·10·max(up, down) + 1, 1/max(up, down), window=('kaiser', 5.0)),
 * normalised to unit DC gain over all phases. Cut-off at the lower Nyquist frequency itself, so it attenuates
 * only ≈ 6 dB there and lets some aliasing through just above it: use it to reproduce training features
 * exactly, not for its response. (A ratio with more than 512 phases, e.g. 44101 Hz, gets the same kernel
 * interpolated between 256 phases and normalised per phase: close to scipy, not bit-exact.)
 */
export interface ScipyResamplePolySpec {
  kind: 'scipy-resample-poly';
}

export type ResamplerSpec = KaiserResamplerSpec | ScipyResamplePolySpec;

/** Alias-free: flat (±0.001 dB measured) to 0.95 × the lower Nyquist frequency, ≥ 80 dB down from it on. */
export const ANTI_ALIASED_RESAMPLER_SPEC: Readonly<KaiserResamplerSpec> = {
  kind: 'kaiser',
  passbandEdge: 0.95,
  stopbandEdge: 1.0,
  stopbandAttenuationDb: 80,
};

export const SCIPY_RESAMPLE_POLY_SPEC: Readonly<ScipyResamplePolySpec> = { kind: 'scipy-resample-poly' };

/**
 * The default is the training package's resampler (`features/resample.py`: scipy resample_poly), reproduced to
 * the float32 bit: a model then sees at run time the features it was trained on (the anti-aliased spec moves
 * the paper preset's LPC cepstra by up to 0.8 training std on a 44.1 kHz GRID clip). Pass
 * `ANTI_ALIASED_RESAMPLER_SPEC` for a clean response where training parity does not matter.
 */
export const DEFAULT_RESAMPLER_SPEC: Readonly<ResamplerSpec> = SCIPY_RESAMPLE_POLY_SPEC;

/** Supported rates, Hz: what AudioContexts offer (8–96 kHz) and what models want (8040, 16000). */
export const MIN_RESAMPLER_RATE_HZ = 8000;
export const MAX_RESAMPLER_RATE_HZ = 96000;

/** Above this many distinct phases the table holds this many and interpolates between neighbours. */
const MAX_EXACT_PHASES = 512;
const INTERPOLATED_PHASES = 256;

/**
 * A polyphase windowed-sinc (Kaiser) filter for the ratio `fromHz / toHz`, reduced to `inputStep / phaseDenominator`.
 * Output sample n sits at input time t_n = n · inputStep / phaseDenominator (input samples): the output is
 * time-aligned with the input (zero phase), and a stream must see `halfTaps` input samples past t_n to emit it.
 */
export interface ResamplerFilter {
  fromHz: number;
  toHz: number;
  /** Numerator of the reduced ratio fromHz/toHz: t_n advances by inputStep / phaseDenominator per output. */
  inputStep: number;
  /** Denominator of the reduced ratio: the fractional position is remainder / phaseDenominator. */
  phaseDenominator: number;
  /** Half the support of the kernel, in input samples; each output reads `2 · halfTaps` input samples. */
  halfTaps: number;
  /** Rows in the table: phaseDenominator (exact) or INTERPOLATED_PHASES (+1 guard row), see `exactPhases`. */
  phaseCount: number;
  /** True when each remainder has its own row; false when rows are interpolated linearly. */
  exactPhases: boolean;
  /**
   * [phaseCount, 2 · halfTaps] row-major: row p, column m weighs input sample floor(t) − halfTaps + 1 + m for
   * the fractional position p / rows. Each row sums to 1 (exact DC gain).
   */
  coefficients: Float64Array;
  /** Cut-off of the anti-aliasing low-pass, Hz (middle of the transition band). */
  cutoffHz: number;
}

function greatestCommonDivisor(a: number, b: number): number {
  while (b !== 0) [a, b] = [b, a % b];
  return a;
}

/** Throws UNSUPPORTED_SAMPLE_RATE unless `rateHz` is an integer rate the resampler takes; `name` says whose. */
export function checkResamplerRate(name: string, rateHz: number): void {
  if (!Number.isInteger(rateHz) || rateHz < MIN_RESAMPLER_RATE_HZ || rateHz > MAX_RESAMPLER_RATE_HZ) {
    throw new SpeechFaceError(
      'UNSUPPORTED_SAMPLE_RATE',
      `${name} ${rateHz} Hz is not supported: the resampler takes integer rates from ${MIN_RESAMPLER_RATE_HZ} to ` +
        `${MAX_RESAMPLER_RATE_HZ} Hz`,
    );
  }
}

function checkSpec(spec: ResamplerSpec): void {
  if (spec.kind === 'scipy-resample-poly') return;
  const { passbandEdge, stopbandEdge, stopbandAttenuationDb } = spec;
  if (!(passbandEdge > 0 && passbandEdge < stopbandEdge && stopbandEdge <= 1.5 && stopbandAttenuationDb >= 21)) {
    throw new SpeechFaceError(
      'INVALID_OPTIONS',
      `resampler spec ${JSON.stringify(spec)} is invalid: need 0 < passbandEdge < stopbandEdge ≤ 1.5 and ` +
        `stopbandAttenuationDb ≥ 21`,
    );
  }
}

/** The kernel a spec gives: cut-off, window half-width (input samples, may be fractional) and Kaiser beta. */
interface KernelShape {
  cutoffHz: number;
  halfWidth: number;
  beta: number;
  /** 'row': every phase sums to 1; 'all phases': the whole filter sums to the phase count (scipy's firwin). */
  dcNormalization: 'row' | 'all phases';
}

function kernelShape(fromHz: number, toHz: number, spec: ResamplerSpec, up: number, down: number): KernelShape {
  const lowerNyquistHz = Math.min(fromHz, toHz) / 2;
  if (spec.kind === 'scipy-resample-poly') {
    // half_len = 10·max(up, down) taps at the upsampled rate = 10·max(up, down)/up input samples.
    return {
      cutoffHz: lowerNyquistHz,
      halfWidth: (10 * Math.max(up, down)) / up,
      beta: 5,
      dcNormalization: 'all phases',
    };
  }
  const transitionCyclesPerInputSample = ((spec.stopbandEdge - spec.passbandEdge) * lowerNyquistHz) / fromHz;
  return {
    cutoffHz: ((spec.passbandEdge + spec.stopbandEdge) / 2) * lowerNyquistHz,
    halfWidth: Math.max(1, Math.ceil(kaiserOrder(spec.stopbandAttenuationDb, transitionCyclesPerInputSample) / 2)),
    beta: kaiserBeta(spec.stopbandAttenuationDb),
    dcNormalization: 'row',
  };
}

/** sin(πx)/(πx), 1 at 0. */
function normalizedSinc(x: number): number {
  if (x === 0) return 1;
  const piX = Math.PI * x;
  return Math.sin(piX) / piX;
}

export function designResamplerFilter(
  fromHz: number,
  toHz: number,
  spec: ResamplerSpec = DEFAULT_RESAMPLER_SPEC,
): ResamplerFilter {
  checkResamplerRate('input rate', fromHz);
  checkResamplerRate('output rate', toHz);
  checkSpec(spec);
  const divisor = greatestCommonDivisor(fromHz, toHz);
  const inputStep = fromHz / divisor;
  const phaseDenominator = toHz / divisor;

  const shape = kernelShape(fromHz, toHz, spec, phaseDenominator, inputStep);
  const { cutoffHz, halfWidth, beta } = shape;
  const halfTaps = Math.ceil(halfWidth);
  // Cut-off in cycles per input sample, doubled: the kernel is 2fc · sinc(2fc · τ).
  const twiceCutoff = (2 * cutoffHz) / fromHz;

  const exactPhases = phaseDenominator <= MAX_EXACT_PHASES;
  const rows = exactPhases ? phaseDenominator : INTERPOLATED_PHASES;
  // The interpolated table has a guard row at fraction 1 so row p + 1 always exists.
  const phaseCount = exactPhases ? rows : rows + 1;
  const taps = 2 * halfTaps;
  const coefficients = new Float64Array(phaseCount * taps);
  for (let p = 0; p < phaseCount; p++) {
    const fraction = p / rows;
    for (let m = 0; m < taps; m++) {
      // Distance from the output instant to input sample floor(t) − halfTaps + 1 + m, in input samples.
      const offset = fraction + halfTaps - 1 - m;
      coefficients[p * taps + m] =
        twiceCutoff * normalizedSinc(twiceCutoff * offset) * kaiserWindowAt(offset / halfWidth, beta);
    }
  }
  if (shape.dcNormalization === 'all phases' && exactPhases) {
    // Each of the `rows` phases then sums to 1 on average, as scipy's firwin(scale=True)·up does.
    let total = 0;
    for (const value of coefficients) total += value;
    for (let i = 0; i < coefficients.length; i++) coefficients[i] = ((coefficients[i] ?? 0) * rows) / total;
  } else {
    for (let p = 0; p < phaseCount; p++) {
      const row = coefficients.subarray(p * taps, (p + 1) * taps);
      let rowSum = 0;
      for (const value of row) rowSum += value;
      row.forEach((value, m) => (row[m] = value / rowSum));
    }
  }
  return { fromHz, toHz, inputStep, phaseDenominator, halfTaps, phaseCount, exactPhases, coefficients, cutoffHz };
}

/**
 * Seconds a resampler from `fromHz` to `toHz` delays its input (its filter's half length; 0 at equal rates): what
 * `StreamingResampler.latencySeconds` says, without building one.
 */
export function resamplerLatencySeconds(
  fromHz: number,
  toHz: number,
  spec: ResamplerSpec = DEFAULT_RESAMPLER_SPEC,
): number {
  return fromHz === toHz ? 0 : designResamplerFilter(fromHz, toHz, spec).halfTaps / fromHz;
}
