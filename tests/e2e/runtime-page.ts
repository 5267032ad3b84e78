// The runtime's browser-test page: exposes the runtime's public API as `window.speechface` for page.evaluate
// (the runtime modules only, not three.js, to keep the dev server quick), and records AudioBufferSourceNodes
// connected to the destination so a test can tap what the library plays (`window.playedNodes`).
import * as audio from '../../src/audio/index.ts';
import * as errors from '../../src/errors.ts';
import * as inference from '../../src/inference/index.ts';
import * as sources from '../../src/sources/index.ts';
import * as runtime from '../../src/speechface.ts';

const speechface = { ...audio, ...errors, ...inference, ...sources, ...runtime };

declare global {
  interface Window {
    speechface: typeof speechface;
    playedNodes: AudioNode[];
    pageReady: boolean;
  }
}

window.speechface = speechface;
window.playedNodes = [];
const connect = AudioNode.prototype.connect as (this: AudioNode, ...args: unknown[]) => unknown;
AudioNode.prototype.connect = function (this: AudioNode, ...args: unknown[]) {
  if (args[0] instanceof AudioDestinationNode && this instanceof AudioBufferSourceNode) window.playedNodes.push(this);
  return connect.apply(this, args);
} as typeof AudioNode.prototype.connect;
window.pageReady = true;
