/**
 * Radix-2 FFTs preallocated for one size. `ComplexFft` transforms `real` / `imaginary` [size] in place;
 * `RealFft` zero-pads a real frame to `size` samples and returns |X[k]|² for k = 0..size/2 (numpy:
 * `np.abs(np.fft.rfft(frame, size)) ** 2`), computed with one complex FFT of size/2 (even samples as the real
 * part, odd as the imaginary, then split). Neither allocates per call.
 */

function checkPowerOfTwo(size: number, smallest: number): void {
  if (!Number.isInteger(size) || size < smallest || (size & (size - 1)) !== 0) {
    throw new RangeError(`FFT size ${size} is not a power of two ≥ ${smallest}: choose e.g. 256 or 512`);
  }
}

/** An in-place complex FFT, X[k] = Σ_n x[n]·e^{−2πikn/size} (`forward`) and its unscaled inverse (`inverse`). */
export class ComplexFft {
  readonly size: number;
  /** The complex signal, transformed in place: [size] each. */
  readonly real: Float64Array;
  readonly imaginary: Float64Array;
  /** cos / sin(2πk / size), k = 0..size/2 − 1. */
  private readonly cosTable: Float64Array;
  private readonly sinTable: Float64Array;
  private readonly bitReversed: Uint32Array;

  constructor(size: number) {
    checkPowerOfTwo(size, 1);
    this.size = size;
    this.real = new Float64Array(size);
    this.imaginary = new Float64Array(size);
    this.cosTable = new Float64Array(Math.max(1, size / 2));
    this.sinTable = new Float64Array(Math.max(1, size / 2));
    for (let k = 0; k < size / 2; k++) {
      this.cosTable[k] = Math.cos((2 * Math.PI * k) / size);
      this.sinTable[k] = Math.sin((2 * Math.PI * k) / size);
    }
    this.bitReversed = new Uint32Array(size);
    const bits = Math.log2(size);
    for (let i = 0; i < size; i++) {
      let reversed = 0;
      for (let b = 0; b < bits; b++) reversed |= ((i >> b) & 1) << (bits - 1 - b);
      this.bitReversed[i] = reversed;
    }
  }

  /** X = DFT(x) in place. */
  forward(): void {
    this.transform(-1);
  }

  /** x = Σ_k X[k]·e^{+2πikn/size} in place (not divided by size). */
  inverse(): void {
    this.transform(1);
  }

  private transform(sign: number): void {
    const { size, real, imaginary, bitReversed, cosTable, sinTable } = this;
    // Hot loops: every index is in range by construction.
    for (let i = 0; i < size; i++) {
      const j = bitReversed[i]!;
      if (j > i) {
        const re = real[i]!;
        const im = imaginary[i]!;
        real[i] = real[j]!;
        imaginary[i] = imaginary[j]!;
        real[j] = re;
        imaginary[j] = im;
      }
    }
    // Spans 2 and 4 have the twiddles 1 and ±i: butterflies without multiplications.
    if (size >= 2) {
      for (let a = 0; a < size; a += 2) {
        const br = real[a + 1]!;
        const bi = imaginary[a + 1]!;
        const ar = real[a]!;
        const ai = imaginary[a]!;
        real[a + 1] = ar - br;
        imaginary[a + 1] = ai - bi;
        real[a] = ar + br;
        imaginary[a] = ai + bi;
      }
    }
    if (size >= 4) {
      for (let a = 0; a < size; a += 4) {
        const r0 = real[a]!;
        const i0 = imaginary[a]!;
        const r1 = real[a + 1]!;
        const i1 = imaginary[a + 1]!;
        const r2 = real[a + 2]!;
        const i2 = imaginary[a + 2]!;
        // e^{±iπ/2}·x3 = ±i·x3
        const t3r = -sign * imaginary[a + 3]!;
        const t3i = sign * real[a + 3]!;
        real[a] = r0 + r2;
        imaginary[a] = i0 + i2;
        real[a + 2] = r0 - r2;
        imaginary[a + 2] = i0 - i2;
        real[a + 1] = r1 + t3r;
        imaginary[a + 1] = i1 + t3i;
        real[a + 3] = r1 - t3r;
        imaginary[a + 3] = i1 - t3i;
      }
    }
    for (let span = 8; span <= size; span *= 2) {
      const half = span / 2;
      const tableStep = size / span;
      for (let k = 0; k < half; k++) {
        const wr = cosTable[k * tableStep]!;
        const wi = sign * sinTable[k * tableStep]!; // e^{±2πik/span}
        for (let a = k; a < size; a += span) {
          const b = a + half;
          const br = real[b]!;
          const bi = imaginary[b]!;
          const tr = wr * br - wi * bi;
          const ti = wr * bi + wi * br;
          const ar = real[a]!;
          const ai = imaginary[a]!;
          real[b] = ar - tr;
          imaginary[b] = ai - ti;
          real[a] = ar + tr;
          imaginary[a] = ai + ti;
        }
      }
    }
  }
}

export class RealFft {
  readonly size: number;
  private readonly half: ComplexFft;
  /** cos / sin(2πk / size), k = 0..size/2: the split's twiddles. */
  private readonly cosTable: Float64Array;
  private readonly sinTable: Float64Array;

  constructor(size: number) {
    checkPowerOfTwo(size, 2);
    this.size = size;
    this.half = new ComplexFft(size / 2);
    this.cosTable = new Float64Array(size / 2 + 1);
    this.sinTable = new Float64Array(size / 2 + 1);
    for (let k = 0; k <= size / 2; k++) {
      this.cosTable[k] = Math.cos((2 * Math.PI * k) / size);
      this.sinTable[k] = Math.sin((2 * Math.PI * k) / size);
    }
  }

  /** |rfft(frame, size)|² into `out` [size / 2 + 1]; `frame` longer than `size` is truncated as numpy does. */
  powerSpectrum(frame: Float64Array, out: Float64Array = new Float64Array(this.size / 2 + 1)): Float64Array {
    const { half, cosTable, sinTable } = this;
    const m = this.size / 2;
    const { real, imaginary } = half;
    const length = Math.min(frame.length, this.size);
    // z[n] = x[2n] + i·x[2n+1], zero-padded.
    for (let n = 0; n < m; n++) {
      real[n] = 2 * n < length ? frame[2 * n]! : 0;
      imaginary[n] = 2 * n + 1 < length ? frame[2 * n + 1]! : 0;
    }
    half.forward();
    // With Z = DFT_m(z): E[k] = (Z[k] + conj Z[m−k]) / 2 (the even samples' DFT), O[k] = (Z[k] − conj Z[m−k]) / 2i
    // (the odd samples'), X[k] = E[k] + e^{−2πik/size}·O[k], k = 0..m (Z[m] = Z[0]).
    for (let k = 0; k <= m; k++) {
      const kk = k === m ? 0 : k;
      const mk = k === 0 ? 0 : m - k;
      const zr = real[kk]!;
      const zi = imaginary[kk]!;
      const cr = real[mk]!;
      const ci = -imaginary[mk]!; // conj Z[m − k]
      const er = 0.5 * (zr + cr);
      const ei = 0.5 * (zi + ci);
      // (Z − conj Z[m−k]) / 2i = (dr + i·di) / 2i = (di − i·dr) / 2
      const or = 0.5 * (zi - ci);
      const oi = -0.5 * (zr - cr);
      const wr = cosTable[k]!;
      const wi = -sinTable[k]!;
      const xr = er + wr * or - wi * oi;
      const xi = ei + wr * oi + wi * or;
      out[k] = xr * xr + xi * xi;
    }
    return out;
  }
}
