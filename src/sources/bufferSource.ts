// A whole recording (AudioBuffer, encoded bytes or URL): decoded, analysed completely before it plays, then played
// with its FAP frames placed at the context time each sample is scheduled to play, so face and sound are in sync.
import { decodeBufferAudio, monoSamples, type BufferAudio } from '../audio/decodeAudio.ts';
import { SpeechActivityDetector } from '../audio/speechActivity.ts';
import { SpeechFaceError } from '../errors.ts';
import { analyzeAudio } from '../inference/analyzeAudio.ts';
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

export function bufferSource(audio: BufferAudio, options: { startDelaySeconds?: number } = {}): SoundBufferSource {
  const startDelaySeconds = options.startDelaySeconds ?? DEFAULT_START_DELAY_SECONDS;
  if (!(startDelaySeconds >= 0 && startDelaySeconds <= 10))
    throw new SpeechFaceError('INVALID_OPTIONS', `startDelaySeconds must be 0-10 s, got ${startDelaySeconds}`);
  return { kind: 'buffer', audio, startDelaySeconds };
}

export async function openBufferSource(source: SoundBufferSource, wiring: SourceWiring): Promise<Connection> {
  const { context, sink } = wiring;
  const buffer = await decodeBufferAudio(context, source.audio);
  const mono = monoSamples(buffer);
  const frames = await analyzeAudio(wiring.model, mono, buffer.sampleRate);
  const activity = new SpeechActivityDetector(buffer.sampleRate, wiring.speech);
  const node = context.createBufferSource();
  node.buffer = buffer;
  node.connect(context.destination);
  const startTime = context.currentTime + source.startDelaySeconds;
  node.onended = () => sink.sourceEnded();
  node.start(startTime);
  sink.addFrames(frames.map((frame) => ({ ...frame, time: frame.time + startTime })));
  sink.addSpeechEvents([...activity.push(mono, startTime), ...activity.flush(startTime)]);
  return {
    mode: 'playback',
    release: () => {
      node.onended = null;
      try {
        node.stop();
      } catch {
        // not started or already stopped
      }
      node.disconnect();
    },
  };
}
