// The face half of the public entry (src/index.ts re-exports these folders): the face suites import it, so they
// run without the runtime's audio and inference modules.
export * from '../../../src/fap/index.ts';
export * from '../../../src/face/index.ts';
export * from '../../../src/retarget/index.ts';
export { SpeechFaceError, isSpeechFaceError } from '../../../src/errors.ts';
