// Source wiring: one module per source kind (descriptor + how it is opened), the live capture they share, and the
// interface they deliver through. Imports audio/ and inference/, never the face (docs/DEVELOPING.md).
export * from './bufferSource.ts';
export * from './captureChunkPlan.ts';
export * from './connection.ts';
export * from './frameSink.ts';
export * from './liveCapture.ts';
export * from './liveChunks.ts';
export * from './mediaElementSource.ts';
export * from './mediaStreamSource.ts';
export * from './microphoneSource.ts';
export * from './pushSource.ts';
export * from './speechSource.ts';
export * from './trackEnd.ts';
