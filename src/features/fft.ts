/**
 * A radix-2 FFT of a real frame, preallocated for one size: `powerSpectrum` zero-pads a frame to `size`
 * samples and returns |X[k]|² for k = 0..size/2 (numpy: `np.abs(np.fft.rfft(frame, size)) ** 2`).
 */
export class RealFft {
  readonly size: number;
  private readonly real: Float64Array;
  private readonly imaginary: Float64Array;
  private readonly cosTable: Float64Array;
  private readonly sinTable: Float64Array;
  private readonly bitReversed: Uint32Array;

  constructor(size: number) {
    if (!Number.isInteger(size) || size < 2 || (size & (size - 1)) !== 0) {
      throw new RangeError(`FFT size ${size} is not a power of two ≥ 2: choose e.g. 256 or 512`);
    }
    this.size = size;
    this.real = new Float64Array(size);
    this.imaginary = new Float64Array(size);
    this.cosTable = new Float64Array(size / 2);
    this.sinTable = new Float64Array(size / 2);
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

  /** |rfft(frame, size)|² into `out` [size / 2 + 1]; `frame` longer than `size` is truncated as numpy does. */
  powerSpectrum(frame: Float64Array, out: Float64Array = new Float64Array(this.size / 2 + 1)): Float64Array {
    this.transform(frame);
    for (let k = 0; k <= this.size / 2; k++) {
      const re = this.real[k] ?? 0;
      const im = this.imaginary[k] ?? 0;
      out[k] = re * re + im * im;
    }
    return out;
  }

  /** The complex spectrum of `frame` (zero-padded) left in `real` / `imaginary` [size]. */
  private transform(frame: Float64Array): void {
    const { size, real, imaginary, bitReversed, cosTable, sinTable } = this;
    for (let i = 0; i < size; i++) {
      real[bitReversed[i] ?? 0] = i < frame.length ? (frame[i] ?? 0) : 0;
      imaginary[i] = 0;
    }
    for (let span = 2; span <= size; span *= 2) {
      const half = span / 2;
      const tableStep = size / span;
      for (let start = 0; start < size; start += span) {
        for (let k = 0; k < half; k++) {
          const wr = cosTable[k * tableStep] ?? 0;
          const wi = -(sinTable[k * tableStep] ?? 0); // e^{−2πik/span}
          const a = start + k;
          const b = a + half;
          const br = real[b] ?? 0;
          const bi = imaginary[b] ?? 0;
          const tr = wr * br - wi * bi;
          const ti = wr * bi + wi * br;
          real[b] = (real[a] ?? 0) - tr;
          imaginary[b] = (imaginary[a] ?? 0) - ti;
          real[a] = (real[a] ?? 0) + tr;
          imaginary[a] = (imaginary[a] ?? 0) + ti;
        }
      }
    }
  }
}
