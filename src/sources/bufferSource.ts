// A whole recording (AudioBuffer, encoded bytes or URL): decoded, analysed completely before it plays, then played
// with its FAP frames placed at the context time each sample is scheduled to play, so face and sound are in sync.
import { SpeechFaceError } from '../errors.ts';
import { analyzeAudio } from '../inference/analyzeAudio.ts';
import type { LoadedModel } from '../inference/loadModel.ts';
import { SpeechActivityDetector, type SpeechActivityOptions } from '../inference/speechActivity.ts';
import type { FrameSink } from './frameSink.ts';
import type { BufferAudio, BufferSource } from './sources.ts';

export async function decodeBufferAudio(context: BaseAudioContext, audio: BufferAudio): Promise<AudioBuffer> {
  if (typeof AudioBuffer !== 'undefined' && audio instanceof AudioBuffer) return audio;
  let bytes: ArrayBuffer;
  if (audio instanceof ArrayBuffer)
    bytes = audio.slice(0); // decodeAudioData detaches its argument
  else if (typeof Blob !== 'undefined' && audio instanceof Blob) bytes = await audio.arrayBuffer();
  else if (typeof audio === 'string' || audio instanceof URL) {
    const url = String(audio);
    let response: Response;
    try {
      response = await fetch(url);
    } catch (error) {
      throw new SpeechFaceError('UNSUPPORTED_INPUT', `fetching the audio ${url} failed: ${String(error)}`, {
        cause: error,
      });
    }
    if (!response.ok)
      throw new SpeechFaceError('UNSUPPORTED_INPUT', `fetching the audio ${url} gave HTTP ${response.status}`);
    bytes = await response.arrayBuffer();
  } else throw new SpeechFaceError('UNSUPPORTED_INPUT', 'bufferSource takes an AudioBuffer, ArrayBuffer, Blob or URL');
  try {
    return await context.decodeAudioData(bytes);
  } catch (error) {
    throw new SpeechFaceError('UNSUPPORTED_INPUT', `the browser could not decode the audio (${String(error)})`, {
      cause: error,
    });
  }
}

/** Mono mixdown `[frames]`, clipped to [−1, 1] (decoded lossy audio may overshoot full scale slightly). */
export function monoSamples(buffer: AudioBuffer): Float32Array {
  const mono = new Float32Array(buffer.length);
  for (let c = 0; c < buffer.numberOfChannels; c += 1) {
    const channel = buffer.getChannelData(c);
    for (let i = 0; i < mono.length; i += 1) mono[i]! += channel[i]!;
  }
  for (let i = 0; i < mono.length; i += 1) mono[i] = Math.max(-1, Math.min(1, mono[i]! / buffer.numberOfChannels));
  return mono;
}

export class BufferPlayback {
  private constructor(
    private readonly node: AudioBufferSourceNode,
    /** Context time at which the first sample plays, seconds. */
    readonly startTime: number,
    readonly durationSeconds: number,
  ) {}

  static async start(
    context: AudioContext,
    source: BufferSource,
    model: LoadedModel,
    sink: FrameSink,
    speech: SpeechActivityOptions,
  ): Promise<BufferPlayback> {
    const buffer = await decodeBufferAudio(context, source.audio);
    const mono = monoSamples(buffer);
    const frames = await analyzeAudio(model, mono, buffer.sampleRate);
    const activity = new SpeechActivityDetector(buffer.sampleRate, speech);
    const node = context.createBufferSource();
    node.buffer = buffer;
    node.connect(context.destination);
    const startTime = context.currentTime + source.startDelaySeconds;
    node.onended = () => sink.sourceEnded();
    node.start(startTime);
    sink.addFrames(frames.map((frame) => ({ ...frame, time: frame.time + startTime })));
    sink.addSpeechEvents([...activity.push(mono, startTime), ...activity.flush(startTime)]);
    return new BufferPlayback(node, startTime, buffer.duration);
  }

  stop(): void {
    this.node.onended = null;
    try {
      this.node.stop();
    } catch {
      // not started or already stopped
    }
    this.node.disconnect();
  }
}
