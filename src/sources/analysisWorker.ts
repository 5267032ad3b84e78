// The analysis Worker: features and inference off the main thread. It loads its own copy of each model (one
// onnxruntime-web import and wasm instance, a session per model), then serves jobs, each naming its model
// (analysisProtocol.ts): a live capture, fed by the capture worklet straight through the worklet's transferred
// port, and whole recordings, analysed in blocks ahead of their playback. It posts FAP frames (clamped to FAP_LIMITS
// on the main thread, as every source's are) and speech events; the main thread keeps the timeline and the face.
import { SpeechActivityDetector, type SpeechActivityOptions, type SpeechEvent } from '../audio/speechActivity.ts';
import { SpeechFaceError, isSpeechFaceError } from '../errors.ts';
import { analyzeRawBlocks, createFapStream } from '../inference/analyzeAudio.ts';
import type { ModelFrame } from '../inference/fapStream.ts';
import { loadModel, type LoadedModel } from '../inference/loadModel.ts';
import type { OnnxRuntimeModule } from '../inference/onnxRuntimeModule.ts';
import type { AnalysisCommand, AnalysisReply } from './analysisProtocol.ts';
import { importOnnxRuntime } from './workerOnnxRuntime.ts';
import { liveChunkAnalyser, type AnalysedChunk } from './liveChunks.ts';
import { listenToCapture } from './trackFrameCapture.ts';
import { utteranceAnalyser, type UtteranceAnalyser } from './utteranceAnalysis.ts';

declare const self: {
  onmessage: ((event: MessageEvent<AnalysisCommand>) => void) | null;
  postMessage(message: AnalysisReply, transfer?: Transferable[]): void;
};

/** The models loaded by 'init', in its order (jobs name theirs by index); empty before. */
let models: LoadedModel[] = [];
/** Running jobs: what stops each. */
const jobs = new Map<number, () => void>();

const post = (reply: AnalysisReply): void => self.postMessage(reply);

function failure(id: number, error: unknown): AnalysisReply {
  return isSpeechFaceError(error)
    ? { kind: 'error', id, code: error.code, problem: error.problem }
    : { kind: 'error', id, code: 'INFERENCE_FAILED', problem: `the analysis worker failed: ${String(error)}` };
}

self.onmessage = (event) => {
  const command = event.data;
  switch (command.kind) {
    case 'init':
      void init(command);
      return;
    case 'live-start':
      startLive(command.id, command.model, command.port, command.speech);
      return;
    case 'analyse':
      void analyse(command);
      return;
    case 'utterance':
      startUtterance(command);
      return;
    case 'append':
      recordings.get(command.id)?.(command.channels);
      return;
    case 'end':
      utteranceEnds.get(command.id)?.();
      return;
    case 'stop':
      jobs.get(command.id)?.();
      jobs.delete(command.id);
      return;
  }
};

async function init(command: Extract<AnalysisCommand, { kind: 'init' }>): Promise<void> {
  const failed = (error: unknown, modelFailed: boolean): void => {
    const typed = isSpeechFaceError(error)
      ? error
      : new SpeechFaceError('MODEL_LOAD_FAILED', `the analysis worker could not load the model: ${String(error)}`);
    post({ kind: 'failed', code: typed.code, problem: typed.problem, modelFailed });
  };
  let onnxRuntime: OnnxRuntimeModule;
  try {
    onnxRuntime = await importOnnxRuntime(command.onnxRuntime);
  } catch (error) {
    failed(error, false);
    return;
  }
  const options = {
    onnxRuntime,
    ...(command.wasmPaths !== undefined ? { wasmPaths: command.wasmPaths } : {}),
    // One thread, always: onnxruntime-web's threads are nested workers that load the module holding it, here this
    // worker's own chunk, which then runs the analysis code instead (on a cross-origin isolated page the session
    // never became ready); and a model this small gains nothing from threads.
    numThreads: 1,
    timeoutSeconds: command.timeoutSeconds,
  };
  try {
    // In parallel (their downloads overlap); one failure fails them all (create() fails, the Worker is terminated).
    const loading = await Promise.all(command.models.map((source) => loadModel(source, options)));
    for (const model of loading) await warmUp(model);
    models = loading;
    post({ kind: 'ready', models: loading.map(({ sidecar, timing }) => ({ sidecar, timing })) });
  } catch (error) {
    failed(error, true);
  }
}

/** Seconds of silence analysed once at start: the first inference and the feature code's first run are slow. */
const WARM_UP_SECONDS = 0.2;

/** Samples per push of the live warm-up: about 10 ms, as the capture worklet posts. */
const WARM_UP_CHUNK_SECONDS = 0.01;

/**
 * Runs the model and the feature code once in blocks (a playback's) and once in 10 ms pushes of a live stream (one
 * window per inference call), so that the first job of either kind starts at full speed: a cold live path made the
 * first live frames 70-100 ms later than the rest.
 */
async function warmUp(warming: LoadedModel): Promise<void> {
  const rateHz = warming.timing.sampleRateHz;
  const silence = new Float32Array(Math.round(WARM_UP_SECONDS * rateHz));
  for await (const frames of analyzeRawBlocks(warming, [silence], rateHz)) void frames;
  const live = createFapStream(warming);
  const chunk = Math.max(1, Math.round(WARM_UP_CHUNK_SECONDS * rateHz));
  for (let start = 0; start < silence.length; start += chunk) await live.push(silence.subarray(start, start + chunk));
}

/** Model `index` of 'init'. */
function loaded(index: number): LoadedModel {
  const model = models[index];
  if (!model) throw new SpeechFaceError('INVALID_STATE', `the analysis worker has no model ${index} (not loaded yet)`);
  return model;
}

/**
 * A live capture: each chunk from `port` (the capture worklet's, or a track's read here: trackFrameCapture.ts)
 * through the FAP stream, its frames posted as they are ready.
 */
function startLive(id: number, model: number, port: MessagePort, speech: SpeechActivityOptions): void {
  let analyse: ReturnType<typeof liveChunkAnalyser>;
  try {
    analyse = liveChunkAnalyser(loaded(model), speech);
  } catch (error) {
    post(failure(id, error));
    return;
  }
  let stopped = false;
  const fail = (error: unknown): void => {
    if (!stopped) post(failure(id, error));
  };
  const stopListening = listenToCapture(port, fail, (message) => {
    const arrivedAt = performance.now();
    const postedAtTime = message.kind === 'audio' ? message.postedAtTime : Number.NaN;
    let chunk: AnalysedChunk;
    try {
      chunk = analyse(message);
    } catch (error) {
      post(failure(id, error));
      return;
    }
    const { speechEvents } = chunk;
    chunk.frames.then(
      (frames) => {
        if (stopped || (frames.length === 0 && speechEvents.length === 0)) return;
        const processingSeconds = (performance.now() - arrivedAt) / 1000;
        post({ kind: 'frames', id, frames, speechEvents, processingSeconds, postedAtTime, done: false });
      },
      (error: unknown) => {
        if (!stopped) post(failure(id, error));
      },
    );
  });
  jobs.set(id, () => {
    stopped = true;
    stopListening();
  });
}

/** Recordings and utterances still arriving: where each one's next part goes. */
const recordings = new Map<number, (channels: Float32Array[]) => void>();
/** Utterances still open: what ends each. */
const utteranceEnds = new Map<number, () => void>();

/**
 * A push source's utterance: each appended chunk analysed after the ones before it, its frames posted per block and
 * a reply with `parts` once it is done; 'end' posts the last frames with `done`.
 */
function startUtterance(command: Extract<AnalysisCommand, { kind: 'utterance' }>): void {
  const { id } = command;
  let analyser: UtteranceAnalyser;
  try {
    analyser = utteranceAnalyser(loaded(command.model), command.sampleRateHz, command.startTime);
  } catch (error) {
    post(failure(id, error));
    return;
  }
  let stopped = false;
  let parts = 0;
  const close = (): void => {
    stopped = true;
    recordings.delete(id);
    utteranceEnds.delete(id);
    jobs.delete(id);
  };
  const framesReply = (frames: ModelFrame[], done: boolean, parts?: number): AnalysisReply => ({
    kind: 'frames',
    id,
    frames,
    speechEvents: [],
    processingSeconds: 0,
    postedAtTime: 0,
    done,
    ...(parts !== undefined ? { parts } : {}),
  });
  const fail = (error: unknown): void => {
    if (stopped) return;
    close();
    post(failure(id, error));
  };
  const stoppedNow = (): boolean => stopped;
  recordings.set(id, (channels) => {
    const onFrames = (frames: ModelFrame[]): void => {
      if (!stopped && frames.length > 0) post(framesReply(frames, false));
    };
    analyser.push(channels[0] ?? new Float32Array(0), onFrames, stoppedNow).then(() => {
      parts += 1;
      if (!stopped) post(framesReply([], false, parts));
    }, fail);
  });
  utteranceEnds.set(id, () => {
    recordings.delete(id);
    analyser.end().then((frames) => {
      if (stopped) return;
      close();
      post(framesReply(frames, true));
    }, fail);
  });
  jobs.set(id, close);
}

/**
 * A whole recording in blocks: each block's frames and speech events posted as soon as they are ready. Its parts
 * arrive in order (the first with the command, the rest in 'append's); a block waits for the part that ends it.
 */
async function analyse(command: Extract<AnalysisCommand, { kind: 'analyse' }>): Promise<void> {
  const { id, sampleRateHz, firstBlockSamples, blockSamples } = command;
  const length = command.totalSamples ?? command.channels[0]?.length ?? 0;
  let stopped = false;
  let arrived = (): void => undefined;
  jobs.set(id, () => {
    stopped = true;
    arrived();
  });
  // The recording mixed to mono and clipped as each part comes (audio/decodeAudio.ts monoSamples: float32 sums,
  // divided by the channel count).
  const samples = new Float32Array(length);
  let received = 0;
  const add = (channels: Float32Array[]): void => {
    const count = Math.min(length - received, channels[0]?.length ?? 0);
    if (count <= 0) return;
    const part = samples.subarray(received, received + count);
    part.set(channels[0]!.subarray(0, count));
    for (let c = 1; c < channels.length; c += 1) {
      const channel = channels[c]!;
      for (let i = 0; i < count; i += 1) part[i]! += channel[i]!;
    }
    for (let i = 0; i < count; i += 1) part[i] = Math.max(-1, Math.min(1, part[i]! / channels.length));
    received += count;
    arrived();
  };
  const waitFor = (end: number): Promise<void> =>
    new Promise((resolve) => {
      arrived = () => {
        if (received < end && !stopped) return;
        arrived = () => undefined;
        resolve();
      };
      arrived();
    });
  try {
    if (command.channels.length > 0) add(command.channels);
    recordings.set(id, add);
    const activity = new SpeechActivityDetector(sampleRateHz, command.speech);
    const blocks = async function* (): AsyncGenerator<Float32Array> {
      let start = 0;
      let size = firstBlockSamples;
      while (start < length && !stopped) {
        const end = Math.min(length, start + size);
        await waitFor(end);
        if (stopped) return;
        yield samples.subarray(start, end);
        start = end;
        size = blockSamples;
      }
    };
    let answered = false;
    let pendingEvents: SpeechEvent[] = [];
    let analysedSamples = 0;
    const speechOf = (upTo: number): void => {
      if (upTo > analysedSamples) pendingEvents.push(...activity.push(samples.subarray(analysedSamples, upTo), 0));
      analysedSamples = Math.max(analysedSamples, upTo);
    };
    const generator = analyzeRawBlocks(loaded(command.model), blocks(), sampleRateHz, { blockSamples });
    for await (const frames of generator) {
      if (stopped) return;
      // Speech events up to the samples whose frames are out (the frames lag their samples by the look-ahead).
      const end = frames.length > 0 ? Math.round(frames[frames.length - 1]!.time * sampleRateHz) : 0;
      speechOf(Math.min(length, end));
      // The first block is always answered (its reply starts the playback that sends the later parts).
      if (frames.length > 0 || pendingEvents.length > 0 || !answered) {
        answered = true;
        post({
          kind: 'frames',
          id,
          frames,
          speechEvents: pendingEvents,
          processingSeconds: 0,
          postedAtTime: 0,
          done: false,
        });
        pendingEvents = [];
      }
      // Lets a 'stop' in between blocks (and the event loop) run.
      await new Promise((resolve) => setTimeout(resolve, 0));
    }
    if (stopped) return;
    speechOf(length);
    pendingEvents.push(...activity.flush(0));
    post({
      kind: 'frames',
      id,
      frames: [],
      speechEvents: pendingEvents,
      processingSeconds: 0,
      postedAtTime: 0,
      done: true,
    });
  } catch (error) {
    if (!stopped) post(failure(id, error));
  } finally {
    jobs.delete(id);
    recordings.delete(id);
  }
}
