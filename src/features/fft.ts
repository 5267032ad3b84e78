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
  /**
   * n → n with its log2(size) bits reversed: a caller that writes sample n at `bitReversed[n]` calls
   * `forwardBitReversed` / `inverseBitReversed` and saves the permutation pass.
   */
  readonly bitReversed: Uint32Array;
  /** log2(size): the radix-2 stages. */
  private readonly bits: number;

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
    this.bits = bits;
    for (let i = 0; i < size; i++) {
      let reversed = 0;
      for (let b = 0; b < bits; b++) reversed |= ((i >> b) & 1) << (bits - 1 - b);
      this.bitReversed[i] = reversed;
    }
  }

  /** X = DFT(x) in place. */
  forward(): void {
    this.permute();
    this.transform(-1);
  }

  /** x = Σ_k X[k]·e^{+2πikn/size} in place (not divided by size). */
  inverse(): void {
    this.permute();
    this.transform(1);
  }

  /** `forward` of the signal whose sample n is at `bitReversed[n]`; the result in natural order. */
  forwardBitReversed(): void {
    this.transform(-1);
  }

  /** `inverse` of the spectrum whose bin k is at `bitReversed[k]`; the result in natural order. */
  inverseBitReversed(): void {
    this.transform(1);
  }

  /** Swaps every element with the one at its bit-reversed index. */
  private permute(): void {
    const { size, real, imaginary, bitReversed } = this;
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
  }

  /** The butterflies, on input in bit-reversed order. */
  private transform(sign: number): void {
    const { size, real, imaginary, cosTable, sinTable } = this;
    let h = 1;
    // An odd number of radix-2 stages: the first (twiddle 1) alone, then radix-4 passes over sub-DFTs of 2.
    if ((this.bits & 1) === 1) {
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
      h = 2;
    }
    // Radix-4 passes (two radix-2 stages each): after the bit reversal a block of 4h holds the h-point DFTs
    // G0, G2, G1, G3 of the samples ≡ 0, 2, 1, 3 (mod 4) at a, a + h, a + 2h, a + 3h; with g_r = W^{rk}·G_r[k]
    // (W = e^{±2πi/4h}), X[k + qh] = Σ_r (±i)^{rq}·g_r: three complex multiplications per four outputs.
    for (; h < size; h *= 4) {
      const span = 4 * h;
      const tableStep = size / span;
      for (let k = 0; k < h; k++) {
        // W^k, W^2k, W^3k from cos/sin(2πm/size), m < size/2, and the half-turn symmetry beyond it.
        const m1 = k * tableStep;
        const w1r = cosTable[m1]!;
        const w1i = sign * sinTable[m1]!;
        const m2 = 2 * m1;
        const w2r = cosTable[m2]!;
        const w2i = sign * sinTable[m2]!;
        const m3 = 3 * m1;
        const half = m3 >= size / 2;
        const w3r = half ? -cosTable[m3 - size / 2]! : cosTable[m3]!;
        const w3i = sign * (half ? -sinTable[m3 - size / 2]! : sinTable[m3]!);
        for (let a = k; a < size; a += span) {
          const b = a + h;
          const c = b + h;
          const d = c + h;
          const g0r = real[a]!;
          const g0i = imaginary[a]!;
          const x2r = real[b]!; // G2
          const x2i = imaginary[b]!;
          const x1r = real[c]!; // G1
          const x1i = imaginary[c]!;
          const x3r = real[d]!;
          const x3i = imaginary[d]!;
          const g1r = w1r * x1r - w1i * x1i;
          const g1i = w1r * x1i + w1i * x1r;
          const g2r = w2r * x2r - w2i * x2i;
          const g2i = w2r * x2i + w2i * x2r;
          const g3r = w3r * x3r - w3i * x3i;
          const g3i = w3r * x3i + w3i * x3r;
          const s02r = g0r + g2r;
          const s02i = g0i + g2i;
          const d02r = g0r - g2r;
          const d02i = g0i - g2i;
          const s13r = g1r + g3r;
          const s13i = g1i + g3i;
          // ±i·(g1 − g3), the sign of the transform's exponent
          const t13r = -sign * (g1i - g3i);
          const t13i = sign * (g1r - g3r);
          real[a] = s02r + s13r;
          imaginary[a] = s02i + s13i;
          real[b] = d02r + t13r;
          imaginary[b] = d02i + t13i;
          real[c] = s02r - s13r;
          imaginary[c] = s02i - s13i;
          real[d] = d02r - t13r;
          imaginary[d] = d02i - t13i;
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
    // z[n] = x[2n] + i·x[2n+1], zero-padded, written in bit-reversed order.
    const order = half.bitReversed;
    for (let n = 0; n < m; n++) {
      const slot = order[n]!;
      real[slot] = 2 * n < length ? frame[2 * n]! : 0;
      imaginary[slot] = 2 * n + 1 < length ? frame[2 * n + 1]! : 0;
    }
    half.forwardBitReversed();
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
