// The public entry of speechface: everything a user imports comes from here.
export { VERSION } from './version.ts';
export * from './fap/index.ts';
export * from './features/index.ts';
// The MPEG-4 face (three.js) and avatar retargeting.
export * from './face/index.ts';
export * from './retarget/index.ts';
// The runtime: typed errors, audio sources, model inference, the SpeechFace factory.
export * from './errors.ts';
export * from './audio/index.ts';
export * from './inference/index.ts';
export * from './speechface.ts';
