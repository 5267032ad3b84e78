// The page of `npm run bench` (scripts/bench-peers.ts): one lip-sync method per page, fed the same clips in real
// time, each from an AudioBufferSourceNode in the method's own AudioContext, heard through the speakers. At every
// animation frame the page records the method's mouth opening and the media time of what is heard then (the
// context's output timestamp mapped to page time, minus the clip's scheduled start). Methods:
//
// - `harness`: plays and samples, nothing else (its CPU is subtracted from the others').
// - `energy`: the RMS of the last 1024 samples an AnalyserNode saw (the energy envelope).
// - `live`, `paper`: speechface's live model (what it picks for a live source) or the paper model on the live path:
//   the clip's sound goes to a MediaStreamAudioDestinationNode whose stream `mediaStreamSource` captures, as a WebRTC
//   call or a microphone would; `update(deltaTime)` at every frame, mouth opening −(FAP 4 + FAP 5) (training's
//   `evaluate`).
// - `playback`: speechface's playback model (what it picks for a sound it has whole) on `bufferSource`: the library
//   analyses the clip ahead and plays it itself, in sync with the face; the clip's start is the time it scheduled.
// - `wawa`: wawa-lipsync's `processAudio()` at every frame, on its own context and analyser (what `connectAudio`
//   wires); its one current viseme drives 15 Oculus viseme weights, the current one eased towards 1 and the others
//   towards 0 (a lerp of 0.25 per 60 Hz frame, as an avatar's morph targets follow it).
// - `headaudio`: @met4citizen/headaudio's worklet node with its shipped model (dist/model-en-mixed.bin), the
//   parameters of its README's example, `update(deltaMs)` at every frame; its `onvalue` gives the weights.
//
// A viseme weight vector becomes a mouth opening through speechface's own Oculus viseme presets (the same 15 in
// the same order): opening = Σ weight × −(FAP 4 + FAP 5) of the viseme's preset, in FAP units.
import { HeadAudio } from '@met4citizen/headaudio/modules/headaudio.mjs';
import { Lipsync } from 'wawa-lipsync';
import { VISEMES, VISEME_PRESETS } from '../src/fap/visemes.ts';
import { bufferSource } from '../src/sources/bufferSource.ts';
import { mediaStreamSource } from '../src/sources/mediaStreamSource.ts';
import { SpeechFace } from '../src/speechface.ts';

export type MethodName = 'harness' | 'energy' | 'live' | 'paper' | 'playback' | 'wawa' | 'headaudio';

export interface BenchClip {
  id: string;
  /** Served URL of the clip's WAV. */
  url: string;
  durationSeconds: number;
}

/** A method's mouth opening at each animation frame: media seconds of what was heard, and the opening. */
export interface MouthTrack {
  times: number[];
  opening: number[];
}

interface Method {
  readonly context: AudioContext;
  /** Where a clip's source node connects (the method's input, heard through the speakers). */
  connect(source: AudioNode): void;
  /**
   * Plays a clip itself (a method that plays what it animates), resolving with the context time its first sample
   * plays; absent: the page plays each clip into `connect`.
   */
  playClip?(buffer: AudioBuffer): Promise<number>;
  /** The mouth opening to show now; `deltaSeconds` since the last call. */
  mouth(deltaSeconds: number): number;
  dispose(): Promise<void>;
}

const HEADAUDIO_WORKLET = '/node_modules/@met4citizen/headaudio/dist/headworklet.min.mjs';
const HEADAUDIO_MODEL = '/node_modules/@met4citizen/headaudio/dist/model-en-mixed.bin';
const PAPER_MODEL = '/public/models/paper.json';
const WAWA_LERP_PER_FRAME = 0.25; // at 60 Hz
/** The `when` of the last AudioBufferSourceNode.start on this page: where `bufferSource` scheduled its clip. */
let lastStartWhen = NaN;
const originalStart = AudioBufferSourceNode.prototype.start;
AudioBufferSourceNode.prototype.start = function (this: AudioBufferSourceNode, when?: number, ...rest: number[]) {
  lastStartWhen = when ?? this.context.currentTime;
  return originalStart.call(this, when, ...rest);
};
/** Oculus names as wawa-lipsync and HeadAudio spell them, in speechface's viseme order. */
const OCULUS_NAMES = VISEMES.map(
  (viseme) => `viseme_${({ ih: 'I', oh: 'O', ou: 'U' } as Record<string, string>)[viseme.name] ?? viseme.name}`,
);
/** −(FAP 4 + FAP 5) of each viseme preset, FAP units (0 = lips touching). */
const VISEME_OPENING = VISEME_PRESETS.map((preset) => -((preset[4] ?? 0) + (preset[5] ?? 0)));

function openingOf(weights: ReadonlyMap<string, number>): number {
  let sum = 0;
  OCULUS_NAMES.forEach((name, index) => (sum += (weights.get(name) ?? 0) * VISEME_OPENING[index]!));
  return sum;
}

async function createMethod(name: MethodName): Promise<Method> {
  if (name === 'wawa') {
    const lipsync = new Lipsync();
    // Private in its types, what `connectAudio` wires: source → analyser → destination.
    const internals = lipsync as unknown as { audioContext: AudioContext; analyser: AnalyserNode };
    internals.analyser.connect(internals.audioContext.destination);
    const weights = new Map<string, number>();
    return {
      context: internals.audioContext,
      connect: (source) => source.connect(internals.analyser),
      mouth: (deltaSeconds) => {
        lipsync.processAudio();
        const lerp = 1 - Math.pow(1 - WAWA_LERP_PER_FRAME, deltaSeconds * 60);
        for (const key of OCULUS_NAMES) {
          const target = lipsync.viseme === key ? 1 : 0;
          const weight = weights.get(key) ?? 0;
          weights.set(key, weight + (target - weight) * lerp);
        }
        return openingOf(weights);
      },
      dispose: () => internals.audioContext.close(),
    };
  }
  const context = new AudioContext({ latencyHint: 'interactive' });
  const plain = (mouth: Method['mouth'], input?: AudioNode, dispose?: () => Promise<void>): Method => ({
    context,
    connect: (source) => {
      source.connect(context.destination);
      if (input) source.connect(input);
    },
    mouth,
    dispose: async () => {
      await dispose?.();
      await context.close();
    },
  });
  switch (name) {
    case 'harness':
      return plain(() => 0);
    case 'energy': {
      const analyser = new AnalyserNode(context, { fftSize: 1024 });
      const scratch = new Float32Array(analyser.fftSize);
      return plain(() => {
        analyser.getFloatTimeDomainData(scratch);
        let sum = 0;
        for (const value of scratch) sum += value * value;
        return Math.sqrt(sum / scratch.length);
      }, analyser);
    }
    case 'live':
    case 'paper': {
      const speech = await SpeechFace.create({
        audioContext: context,
        loadTimeoutSeconds: Infinity,
        ...(name === 'paper' ? { model: PAPER_MODEL } : {}),
      });
      const stream = context.createMediaStreamDestination();
      await speech.connect(mediaStreamSource(stream.stream));
      return plain(
        (deltaSeconds) => {
          const frame = speech.update(deltaSeconds);
          return -((frame.values[4] ?? 0) + (frame.values[5] ?? 0));
        },
        stream,
        () => speech.dispose(),
      );
    }
    case 'playback': {
      const speech = await SpeechFace.create({ audioContext: context, loadTimeoutSeconds: Infinity });
      const mouth = (deltaSeconds: number): number => {
        const frame = speech.update(deltaSeconds);
        return -((frame.values[4] ?? 0) + (frame.values[5] ?? 0));
      };
      return {
        ...plain(mouth, undefined, () => speech.dispose()),
        playClip: async (buffer) => {
          lastStartWhen = NaN;
          await speech.connect(bufferSource(buffer));
          return lastStartWhen;
        },
      };
    }
    case 'headaudio': {
      await context.audioWorklet.addModule(HEADAUDIO_WORKLET);
      const node = new HeadAudio(context, { parameterData: { vadGateActiveDb: -40, vadGateInactiveDb: -60 } });
      await node.loadModel(HEADAUDIO_MODEL);
      const weights = new Map<string, number>();
      node.onvalue = (key, value) => weights.set(key, value);
      return plain((deltaSeconds) => {
        node.update(deltaSeconds * 1000);
        return openingOf(weights);
      }, node);
    }
  }
}

let method: Method | undefined;
let buffers: AudioBuffer[] = [];

/** The context time being heard at page time `nowMs`, s. */
function heardTime(context: AudioContext, nowMs: number): number {
  const stamp = context.getOutputTimestamp();
  if (stamp.contextTime !== undefined && stamp.performanceTime !== undefined && stamp.performanceTime > 0)
    return stamp.contextTime + (nowMs - stamp.performanceTime) / 1000;
  return context.currentTime - (context.outputLatency || context.baseLatency || 0);
}

/** Creates the method and decodes the clips (outside the measured window). */
async function setUp(name: MethodName, clips: readonly BenchClip[]): Promise<void> {
  method = await createMethod(name);
  await method.context.resume();
  buffers = [];
  for (const clip of clips) {
    const bytes = await (await fetch(clip.url)).arrayBuffer();
    buffers.push(await method.context.decodeAudioData(bytes));
  }
}

/** Plays every clip in turn in real time, sampling the mouth at every animation frame. */
async function play(gapSeconds: number): Promise<MouthTrack[]> {
  const current = method;
  if (!current) throw new Error('setUp first');
  const tracks: MouthTrack[] = [];
  for (const buffer of buffers) {
    let source: AudioBufferSourceNode | undefined;
    let when: number;
    if (current.playClip) when = await current.playClip(buffer);
    else {
      source = new AudioBufferSourceNode(current.context, { buffer });
      current.connect(source);
      when = current.context.currentTime + 0.05;
      source.start(when);
    }
    const track: MouthTrack = { times: [], opening: [] };
    await new Promise<void>((resolve) => {
      let last = performance.now();
      const tick = (): void => {
        const now = performance.now();
        const opening = current.mouth((now - last) / 1000);
        last = now;
        const time = heardTime(current.context, now) - when;
        if (time >= 0) {
          track.times.push(time);
          track.opening.push(opening);
        }
        if (time > buffer.duration + gapSeconds) resolve();
        else requestAnimationFrame(tick);
      };
      requestAnimationFrame(tick);
    });
    source?.disconnect();
    tracks.push(track);
  }
  return tracks;
}

async function tearDown(): Promise<void> {
  await method?.dispose();
  method = undefined;
}

const bench = { setUp, play, tearDown };
declare global {
  interface Window {
    bench: typeof bench;
    benchReady: boolean;
  }
}
window.bench = bench;
window.benchReady = true;
