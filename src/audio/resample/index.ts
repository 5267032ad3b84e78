export * from './kaiserWindow.ts';
export * from './resample.ts';
export * from './resamplerDesign.ts';
export * from './resamplerError.ts';
export * from './StreamingResampler.ts';
