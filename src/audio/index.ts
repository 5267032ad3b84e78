export * from './resample/index.ts';
export * from './bufferPlayback.ts';
export * from './captureProtocol.ts';
export * from './microphone.ts';
export * from './sources.ts';
export * from './wavFile.ts';
