// Audio: capture (the AudioWorklet and its protocol, the microphone), decoding (WAV, AudioBuffer mixdown),
// resampling and speech activity. Nothing here knows about models or faces (docs/DEVELOPING.md, import direction).
export * from './resample/index.ts';
export * from './captureProtocol.ts';
export * from './decodeAudio.ts';
export * from './microphone.ts';
export * from './speechActivity.ts';
export * from './wavFile.ts';
