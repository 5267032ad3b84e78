// Audio features: pure DSP on Float32Array that mirrors training/speechface_training/features/ (the reference),
// matched against its golden vectors (tests/fixtures/golden) to float32 rounding.
//
//   const config = parseFeatureConfig(sidecar.features);        // typed SpeechFaceError naming what is unsupported
//   const { frames, dimension, data } = computeFeatures(samplesAtConfigRate, config);   // data [frames, dimension]
//   const stream = new StreamingFeatureExtractor(config);       // push(chunk) → the frames it completes
//   const normalizer = new CausalNormalizer(config, sidecar.normalization.mean, sidecar.normalization.std);
//
// Resample to config.sampleRateHz first (resample / StreamingResampler in src/audio/).
export * from './checkSamples.ts';
export * from './computeFeatures.ts';
export * from './energy.ts';
export * from './featureConfig.ts';
export * from './fft.ts';
export * from './filterbankSupport.ts';
export * from './frameAnalyzer.ts';
export * from './framing.ts';
export * from './levinsonDurbin.ts';
export * from './lpcCepstrum.ts';
export * from './melBands.ts';
export * from './normalization.ts';
export * from './powerSpectrum.ts';
export * from './preEmphasis.ts';
export * from './rastaPlp.ts';
export * from './StreamingFeatureExtractor.ts';
export * from './windows.ts';
export * from './yinPitch.ts';
