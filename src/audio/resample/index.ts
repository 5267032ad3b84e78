// Sample-rate conversion, streaming (StreamingResampler: process(input, output) into caller buffers, no
// allocation per block, for the AudioWorklet) and offline (resample), the same code and the same samples.
// Specs: SCIPY_RESAMPLE_POLY_SPEC (the default: bit-exact with the training package's resampler) and
// ANTI_ALIASED_RESAMPLER_SPEC (flat to 0.95 × the lower Nyquist frequency, ≥ 80 dB stopband from it).
export * from './kaiserWindow.ts';
export * from './resample.ts';
export * from './resamplerDesign.ts';
export * from './StreamingResampler.ts';
