// The runtime's browser-test page: exposes the runtime's public API as `window.speechface` for page.evaluate
// (the runtime modules only, not three.js, to keep the dev server quick), and records AudioBufferSourceNodes
// connected to the destination so a test can tap what the library plays (`window.playedNodes`), and when each
// AudioBufferSourceNode was scheduled to start (`window.scheduledStarts`), so a test can check the schedule itself;
// `window.renderUntil` is the render loop the recorders share. The analysis worker's client and its URL are there too
// (`AnalysisWorker`), for the test that compares its frames with the main thread's.
import * as audio from '../../src/audio/index.ts';
import * as errors from '../../src/errors.ts';
import type { FapFrame } from '../../src/fap/fapFrame.ts';
import * as inference from '../../src/inference/index.ts';
import { AnalysisWorker } from '../../src/sources/analysisWorkerClient.ts';
import * as sources from '../../src/sources/index.ts';
import * as runtime from '../../src/speechface.ts';

const speechface = { ...audio, ...errors, ...inference, ...sources, ...runtime, AnalysisWorker };

declare global {
  interface Window {
    speechface: typeof speechface;
    playedNodes: AudioNode[];
    /** Every AudioBufferSourceNode.start: the context time asked for, and the context's time when it was asked, s. */
    scheduledStarts: { when: number; contextTime: number }[];
    pageReady: boolean;
    renderUntil: typeof renderUntil;
  }
}

/**
 * Calls `speech.update` at every animation frame (deltaTime from the page clock, s) until `done(shown, nowMs)` says
 * so, with the frame just shown and the page time (ms).
 */
function renderUntil(speech: runtime.SpeechFace, done: (shown: FapFrame, nowMs: number) => boolean): Promise<void> {
  return new Promise((resolve) => {
    let last = performance.now();
    const tick = (): void => {
      const now = performance.now();
      const shown = speech.update((now - last) / 1000);
      last = now;
      if (done(shown, now)) resolve();
      else requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
  });
}

window.speechface = speechface;
window.renderUntil = renderUntil;
window.playedNodes = [];
const connect = AudioNode.prototype.connect as (this: AudioNode, ...args: unknown[]) => unknown;
AudioNode.prototype.connect = function (this: AudioNode, ...args: unknown[]) {
  if (args[0] instanceof AudioDestinationNode && this instanceof AudioBufferSourceNode) window.playedNodes.push(this);
  return connect.apply(this, args);
} as typeof AudioNode.prototype.connect;
window.scheduledStarts = [];
const start = AudioBufferSourceNode.prototype.start;
AudioBufferSourceNode.prototype.start = function (this: AudioBufferSourceNode, when = 0, ...rest: number[]) {
  window.scheduledStarts.push({ when, contextTime: this.context.currentTime });
  start.call(this, when, ...rest);
};
window.pageReady = true;
