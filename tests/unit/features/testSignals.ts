// Deterministic test signals shared by the feature and resampler tests.

/** Pseudo-random numbers in [0, 1) (mulberry32), so a failing case can be replayed from its seed. */
export function randomGenerator(seed: number): () => number {
  let state = seed >>> 0;
  return () => {
    state = (state + 0x6d2b79f5) >>> 0;
    let t = state;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

/** Uniform white noise in [−amplitude, amplitude), [length]. */
export function whiteNoise(length: number, seed: number, amplitude = 1): Float32Array {
  const random = randomGenerator(seed);
  return Float32Array.from({ length }, () => amplitude * (random() * 2 - 1));
}

/** Split `length` into random chunk sizes from 0 to `maxChunk` (zero-length chunks included on purpose). */
export function randomChunkSizes(length: number, seed: number, maxChunk: number): number[] {
  const random = randomGenerator(seed);
  const sizes: number[] = [];
  let total = 0;
  while (total < length) {
    const size = Math.min(length - total, Math.floor(random() * (maxChunk + 1)));
    sizes.push(size);
    total += size;
  }
  return sizes;
}

/**
 * A speech-like test signal, [samples]: a 140 Hz pulse train through one resonance (voiced) for 0.35 s, white
 * noise (unvoiced) for 0.1 s, 0.15 s of silence, repeated; YIN, RASTA and the normaliser all see changes.
 */
export function speechLike(sampleRateHz: number, seconds: number): Float32Array {
  const length = Math.round(sampleRateHz * seconds);
  const noise = whiteNoise(length, 4, 0.05);
  const out = new Float32Array(length);
  const period = Math.round(sampleRateHz / 140);
  let y1 = 0;
  let y2 = 0;
  for (let n = 0; n < length; n++) {
    const t = n / sampleRateHz;
    const excitation = t % 0.6 < 0.35 ? (n % period === 0 ? 1 : 0) : t % 0.6 < 0.45 ? (noise[n] ?? 0) : 0;
    const y = excitation + 1.6 * y1 - 0.8 * y2;
    y2 = y1;
    y1 = y;
    out[n] = 0.1 * y;
  }
  return out;
}
