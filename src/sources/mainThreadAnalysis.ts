// The main thread's own features and inference, a chunk of its own: imported (`import('./mainThreadAnalysis.ts')`)
// only when a source is analysed on the main thread (a push source; a live or buffer source with
// `analysisThread: 'main'` or where the analysis Worker did not start). A page whose analysis runs in the Worker
// never loads it: the Worker bundles its own copy.
export { ANALYSIS_BLOCK_SAMPLES, analyzeAudio, createFapStream } from '../inference/analyzeAudio.ts';
export { liveChunkAnalyser } from './liveChunks.ts';
