// Inference: the sidecar contract, model loading (onnxruntime-web), context windows, decoding, smoothing and the
// FAP stream (samples at the model's rate in, FAP frames out). Imports audio/ and features/, never sources/.
export * from './analyzeAudio.ts';
export * from './contextWindows.ts';
export * from './decode.ts';
export * from './fapStream.ts';
export * from './fapTimeline.ts';
export * from './featureSequence.ts';
export * from './featureSource.ts';
export * from './loadModel.ts';
export * from './modelFeatures.ts';
export { configureOnnxRuntime, defaultThreadCount, type OnnxRuntimeOptions } from './onnxRuntime.ts';
export * from './readFeatureTiming.ts';
export * from './sidecar.ts';
export * from './smoothing.ts';
export * from './windowTiming.ts';
export * from './withTimeout.ts';
