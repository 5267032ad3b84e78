// The main thread's own features and inference, a chunk of its own: imported (`import('./mainThreadAnalysis.ts')`)
// only when a source is analysed on the main thread (a live, buffer or push source with `analysisThread: 'main'` or
// where the analysis Worker did not start). A page whose analysis runs in the Worker never loads it: the Worker
// bundles its own copy.
export { analyzeAudio } from '../inference/analyzeAudio.ts';
export { liveChunkAnalyser } from './liveChunks.ts';
export { mainThreadUtterances } from './utteranceAnalysis.ts';
