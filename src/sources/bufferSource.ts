// A whole recording (AudioBuffer, encoded bytes or URL): decoded, then played with its FAP frames placed at the
// context time each sample is scheduled to play, so face and sound are in sync. With the analysis worker, playback
// starts once the first block (FIRST_BLOCK_SECONDS) is analysed, and the rest is analysed in blocks ahead of the
// playhead, off the main thread; without one, the whole recording is analysed on the main thread before it plays.
import { decodeBufferAudio, monoSamples, type BufferAudio } from '../audio/decodeAudio.ts';
import { SpeechActivityDetector } from '../audio/speechActivity.ts';
import { SpeechFaceError } from '../errors.ts';
import type { AnalysisJobReply, AnalysisWorker, RecordingJob } from './analysisWorkerClient.ts';
import type { Connection, SourceWiring } from './connection.ts';

/** A recording to play with its face (not `BufferSource`: that name is the DOM's ArrayBuffer-or-view type). */
export interface SoundBufferSource {
  readonly kind: 'buffer';
  readonly audio: BufferAudio;
  /** Seconds between the end of the analysis and the start of playback (scheduling headroom). */
  readonly startDelaySeconds: number;
}

/** Default scheduling headroom between the end of the analysis and the first sample played, seconds. */
const DEFAULT_START_DELAY_SECONDS = 0.05;
/**
 * Audio analysed before playback starts (worker path), seconds: short, so that a file of any length starts at once,
 * and long enough that the next block is analysed before the playhead reaches its frames.
 */
export const FIRST_BLOCK_SECONDS = 0.5;
/** Audio per analysis block after the first (worker path), seconds: each analysed at tens of times real time. */
export const LATER_BLOCK_SECONDS = 2;
/** Audio per part sent to the worker after the first block, seconds (a copy of about 2 MB per channel at 48 kHz). */
const PART_SECONDS = 10;

export function bufferSource(audio: BufferAudio, options: { startDelaySeconds?: number } = {}): SoundBufferSource {
  const startDelaySeconds = options.startDelaySeconds ?? DEFAULT_START_DELAY_SECONDS;
  if (!(startDelaySeconds >= 0 && startDelaySeconds <= 10))
    throw new SpeechFaceError('INVALID_OPTIONS', `startDelaySeconds must be 0-10 s, got ${startDelaySeconds}`);
  return { kind: 'buffer', audio, startDelaySeconds };
}

export async function openBufferSource(source: SoundBufferSource, wiring: SourceWiring): Promise<Connection> {
  const { context, sink } = wiring;
  const buffer = await decodeBufferAudio(context, source.audio);
  const analysis = await wiring.analysis?.();
  if (analysis) return playAnalysingAhead(buffer, source, wiring, analysis);
  const mono = monoSamples(buffer);
  const [{ analyzeAudio }, model] = await Promise.all([import('./mainThreadAnalysis.ts'), wiring.mainThreadModel()]);
  const frames = await analyzeAudio(model, mono, buffer.sampleRate);
  const activity = new SpeechActivityDetector(buffer.sampleRate, wiring.speech);
  const node = context.createBufferSource();
  node.buffer = buffer;
  node.connect(context.destination);
  const startTime = context.currentTime + source.startDelaySeconds;
  node.onended = () => sink.sourceEnded();
  node.start(startTime);
  sink.addFrames(frames.map((frame) => ({ ...frame, time: frame.time + startTime })));
  sink.addSpeechEvents([...activity.push(mono, startTime), ...activity.flush(startTime)]);
  return { mode: 'playback', release: () => stopNode(node) };
}

/**
 * The worker analyses the recording in blocks; playback is scheduled when the first block's frames arrive, and
 * later blocks' frames join the timeline as they come. The analysis runs at tens of times real time, so the
 * playhead does not reach frames still to come; if it did (a starved worker), the face eases to rest there until
 * they arrive, the sound plays on, and the late frames' 'frame' events fire when they arrive.
 */
function playAnalysingAhead(
  buffer: AudioBuffer,
  source: SoundBufferSource,
  wiring: SourceWiring,
  analysis: AnalysisWorker,
): Promise<Connection> {
  const { context, sink } = wiring;
  const rate = buffer.sampleRate;
  const node = context.createBufferSource();
  node.buffer = buffer;
  node.connect(context.destination);
  let startTime: number | undefined;
  let job: RecordingJob | undefined;
  const release = (): void => {
    job?.stop();
    job = undefined;
    stopNode(node);
  };
  const blocks = {
    firstBlockSamples: Math.max(1, Math.round(FIRST_BLOCK_SECONDS * rate)),
    blockSamples: Math.round(LATER_BLOCK_SECONDS * rate),
    totalSamples: buffer.length,
  };
  // Copies of the channels (the mixdown is the worker's): the AudioBuffer keeps playing its own. The first block goes
  // at once; the rest once playback is scheduled, in parts of PART_SECONDS, one per task: no copy of the whole file
  // (57 MB for 5 minutes of stereo 48 kHz) holds up the start or blocks the page, and the worker analyses the first
  // block before it mixes any later part.
  const part = (start: number, end: number): Float32Array[] =>
    Array.from({ length: buffer.numberOfChannels }, (_, c) => buffer.getChannelData(c).slice(start, end));
  const partSamples = Math.round(PART_SECONDS * rate);
  const sendFrom = (start: number): void => {
    if (start >= buffer.length || job === undefined) return;
    const end = Math.min(buffer.length, start + partSamples);
    job.append(part(start, end));
    setTimeout(() => sendFrom(end), 0);
  };
  return new Promise<Connection>((resolve, reject) => {
    const onReply = (reply: AnalysisJobReply): void => {
      if (reply.kind === 'error') {
        const error = new SpeechFaceError(reply.code, reply.problem);
        if (startTime === undefined) {
          release();
          reject(error);
        } else sink.reportError(error);
        return;
      }
      if (startTime === undefined) {
        startTime = context.currentTime + source.startDelaySeconds;
        node.onended = () => sink.sourceEnded();
        node.start(startTime);
        resolve({ mode: 'playback', release });
        sendFrom(blocks.firstBlockSamples);
      }
      for (const frame of reply.frames) frame.time += startTime;
      for (const event of reply.speechEvents) event.time += startTime;
      sink.addFrames(reply.frames);
      sink.addSpeechEvents(reply.speechEvents);
    };
    job = analysis.analyse(part(0, blocks.firstBlockSamples), rate, blocks, wiring.speech, onReply);
  });
}

function stopNode(node: AudioBufferSourceNode): void {
  node.onended = null;
  try {
    node.stop();
  } catch {
    // not started or already stopped
  }
  node.disconnect();
}
