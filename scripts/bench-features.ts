// Benchmark of the TypeScript features and the resampler: µs per feature frame of each preset (batch and
// streaming in 128-sample blocks, the AudioWorklet's quantum), the causal normaliser, and the resampler's
// throughput, latency and measured response. Run: `node scripts/bench-features.mjs` (Node 20 cannot run .ts
// directly; the .mjs loads this file through Vite's module runner). Single-threaded; figures are CPU time on one core.
import { readFileSync } from 'node:fs';
import os from 'node:os';
import {
  ANTI_ALIASED_RESAMPLER_SPEC,
  type ResamplerSpec,
  SCIPY_RESAMPLE_POLY_SPEC,
  StreamingResampler,
} from '../src/audio/index.ts';
import {
  CausalNormalizer,
  computeFeatures,
  parseFeatureConfig,
  StreamingFeatureExtractor,
  type FeatureConfig,
} from '../src/features/index.ts';
import { passbandReport, stopbandReport } from '../tests/unit/audio/resampleMeasure.ts';
import { speechLike } from '../tests/unit/features/testSignals.ts';

const BLOCK_SAMPLES = 128;
const SIGNAL_SECONDS = 10;

function presetConfig(preset: 'paper' | 'default'): FeatureConfig {
  const path = new URL(`../tests/fixtures/golden/features-${preset}-speech.json`, import.meta.url);
  return parseFeatureConfig((JSON.parse(readFileSync(path, 'utf8')) as { features: unknown }).features);
}

/**
 * Median CPU time (user + system, this process) of `runs` calls after one warm-up, milliseconds. CPU time, not
 * wall time: the machine is shared, and wall time would count other people's jobs.
 */
function medianMs(runs: number, body: () => void): number {
  body();
  const times: number[] = [];
  for (let run = 0; run < runs; run++) {
    const start = process.cpuUsage();
    body();
    const used = process.cpuUsage(start);
    times.push((used.user + used.system) / 1000);
  }
  times.sort((a, b) => a - b);
  return times[Math.floor(times.length / 2)] ?? NaN;
}

function benchFeatures(preset: 'paper' | 'default'): void {
  const config = presetConfig(preset);
  const signal = speechLike(config.sampleRateHz, SIGNAL_SECONDS);
  const { frames, dimension } = computeFeatures(signal, config);
  const batchMs = medianMs(5, () => computeFeatures(signal, config));
  const streamingMs = medianMs(5, () => {
    const extractor = new StreamingFeatureExtractor(config);
    for (let start = 0; start < signal.length; start += BLOCK_SAMPLES) {
      extractor.push(signal.subarray(start, start + BLOCK_SAMPLES));
    }
  });
  const raw = computeFeatures(signal, config);
  const zeros = new Array<number>(dimension).fill(0);
  const ones = new Array<number>(dimension).fill(1);
  const normalizeMs = medianMs(5, () => new CausalNormalizer(config, zeros, ones).normalize(raw));
  const perFrame = (ms: number) => ((ms * 1000) / frames).toFixed(1);
  console.log(
    `features ${preset.padEnd(7)} ${config.sampleRateHz} Hz, ${frames} frames × ${dimension}: ` +
      `batch ${perFrame(batchMs)} µs/frame, streaming (${BLOCK_SAMPLES}-sample chunks) ${perFrame(streamingMs)} ` +
      `µs/frame = ${((streamingMs / 1000 / SIGNAL_SECONDS) * 100).toFixed(2)} % of real time; causal ` +
      `normaliser ${perFrame(normalizeMs)} µs/frame`,
  );
}

function benchResampler(fromHz: number, toHz: number, spec: ResamplerSpec): void {
  const resampler = new StreamingResampler(fromHz, toHz, spec);
  const passbandEdge = spec.kind === 'kaiser' ? spec.passbandEdge : 0.75;
  const input = speechLike(fromHz, SIGNAL_SECONDS);
  const output = new Float32Array(resampler.maxOutputLength(BLOCK_SAMPLES));
  const ms = medianMs(5, () => {
    resampler.reset();
    for (let start = 0; start < input.length; start += BLOCK_SAMPLES) {
      resampler.process(input.subarray(start, start + BLOCK_SAMPLES), output);
    }
  });
  const { rippleDb, residualDb } = passbandReport(fromHz, toHz, passbandEdge, spec);
  const stopband =
    fromHz > toHz ? `, stopband (≥ ${toHz / 2} Hz) ${stopbandReport(fromHz, toHz, 1, spec).toFixed(1)} dB` : '';
  const { halfTaps, phaseCount, exactPhases } = resampler.filter;
  console.log(
    `resampler ${spec.kind} ${fromHz} → ${toHz} Hz: ${(input.length / (ms / 1000) / 1e6).toFixed(2)} M input samples/s ` +
      `(${((ms / 1000 / SIGNAL_SECONDS) * 100).toFixed(2)} % of real time), ${2 * halfTaps} taps × ${phaseCount} ` +
      `phases${exactPhases ? '' : ' (interpolated)'}, latency ${(resampler.latencySeconds * 1000).toFixed(2)} ms, ` +
      `passband ripple ±${rippleDb.toFixed(4)} dB to ${passbandEdge * (Math.min(fromHz, toHz) / 2)} Hz, ` +
      `worst alias/image ${residualDb.toFixed(1)} dB${stopband}`,
  );
}

export function main(): void {
  console.log(
    `Node ${process.version}, ${SIGNAL_SECONDS} s synthetic voiced/unvoiced signal, median CPU time of 5 runs; load average ${os.loadavg()[0]?.toFixed(1)} on ${os.cpus().length} cores`,
  );
  benchFeatures('paper');
  benchFeatures('default');
  for (const [fromHz, toHz] of [
    [44100, 16000],
    [48000, 16000],
    [44100, 8040],
    [48000, 8040],
    [96000, 8040],
    [8000, 16000],
  ] as const) {
    benchResampler(fromHz, toHz, ANTI_ALIASED_RESAMPLER_SPEC);
    benchResampler(fromHz, toHz, SCIPY_RESAMPLE_POLY_SPEC);
  }
}
