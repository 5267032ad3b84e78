import { kaiserBeta, kaiserOrder, kaiserWindowAt } from './kaiserWindow.ts';
import { RESAMPLER_ERROR_CODES, ResamplerError } from './resamplerError.ts';

/**
 * The filter spec, as fractions of the Nyquist frequency of the lower of the two rates (the output's when
 * downsampling, the input's when upsampling): flat up to `passbandEdge`, at least `stopbandAttenuationDb` down
 * from `stopbandEdge` on, so nothing at or above the output Nyquist frequency aliases back audibly.
 */
export interface ResamplerSpec {
  /**
   * Passband edge, fraction of the lower Nyquist frequency (default 0.95: flat to 7600 Hz at 16 kHz, the top of
   * the `default` preset's mel bands, as the training side's scipy resample_poly is).
   */
  passbandEdge: number;
  /** Stopband edge, fraction of the lower Nyquist frequency (default 1.0: alias-free). */
  stopbandEdge: number;
  /** Stopband attenuation in dB (default 80; the tests hold it to ≥ 60 dB measured). */
  stopbandAttenuationDb: number;
}

export const DEFAULT_RESAMPLER_SPEC: Readonly<ResamplerSpec> = {
  passbandEdge: 0.95,
  stopbandEdge: 1.0,
  stopbandAttenuationDb: 80,
};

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

function checkRate(name: string, rateHz: number): void {
  if (!Number.isInteger(rateHz) || rateHz < MIN_RESAMPLER_RATE_HZ || rateHz > MAX_RESAMPLER_RATE_HZ) {
    throw new ResamplerError(
      RESAMPLER_ERROR_CODES.unsupportedRate,
      `${name} ${rateHz} Hz is not supported: use an integer rate from ${MIN_RESAMPLER_RATE_HZ} to ` +
        `${MAX_RESAMPLER_RATE_HZ} Hz (create the AudioContext with such a sampleRate)`,
    );
  }
}

function checkSpec(spec: ResamplerSpec): void {
  const { passbandEdge, stopbandEdge, stopbandAttenuationDb } = spec;
  if (!(passbandEdge > 0 && passbandEdge < stopbandEdge && stopbandEdge <= 1.5 && stopbandAttenuationDb >= 21)) {
    throw new ResamplerError(
      RESAMPLER_ERROR_CODES.unsupportedRate,
      `resampler spec ${JSON.stringify(spec)} is invalid: need 0 < passbandEdge < stopbandEdge ≤ 1.5 and ` +
        `stopbandAttenuationDb ≥ 21`,
    );
  }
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
  checkRate('input rate', fromHz);
  checkRate('output rate', toHz);
  checkSpec(spec);
  const divisor = greatestCommonDivisor(fromHz, toHz);
  const inputStep = fromHz / divisor;
  const phaseDenominator = toHz / divisor;

  const lowerNyquistHz = Math.min(fromHz, toHz) / 2;
  const cutoffHz = ((spec.passbandEdge + spec.stopbandEdge) / 2) * lowerNyquistHz;
  const transitionCyclesPerInputSample = ((spec.stopbandEdge - spec.passbandEdge) * lowerNyquistHz) / fromHz;
  const halfTaps = Math.max(1, Math.ceil(kaiserOrder(spec.stopbandAttenuationDb, transitionCyclesPerInputSample) / 2));
  const beta = kaiserBeta(spec.stopbandAttenuationDb);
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
    let rowSum = 0;
    for (let m = 0; m < taps; m++) {
      // Distance from the output instant to input sample floor(t) − halfTaps + 1 + m, in input samples.
      const offset = fraction + halfTaps - 1 - m;
      const value = twiceCutoff * normalizedSinc(twiceCutoff * offset) * kaiserWindowAt(offset / halfTaps, beta);
      coefficients[p * taps + m] = value;
      rowSum += value;
    }
    const row = coefficients.subarray(p * taps, (p + 1) * taps);
    row.forEach((value, m) => (row[m] = value / rowSum));
  }
  return { fromHz, toHz, inputStep, phaseDenominator, halfTaps, phaseCount, exactPhases, coefficients, cutoffHz };
}
