// A recording given as an AudioBuffer, encoded bytes, a Blob or a URL: fetched and decoded by the browser, then
// mixed down to mono for the analysis.
import { SpeechFaceError } from '../errors.ts';

/**
 * A whole recording: an `AudioBuffer`, or the bytes of an encoded file (`ArrayBuffer`, `Uint8Array`: what `fetch`,
 * `FileReader` and Node's `readFile` give) / a `Blob` / a URL, in any format the browser decodes.
 */
export type BufferAudio = AudioBuffer | ArrayBuffer | Uint8Array | Blob | string | URL;

export async function decodeBufferAudio(context: BaseAudioContext, audio: BufferAudio): Promise<AudioBuffer> {
  if (typeof AudioBuffer !== 'undefined' && audio instanceof AudioBuffer) return audio;
  let bytes: ArrayBuffer;
  if (audio instanceof ArrayBuffer)
    bytes = audio.slice(0); // decodeAudioData detaches its argument
  else if (audio instanceof Uint8Array)
    bytes = audio.slice().buffer; // a copy of just its bytes (a view may be part of a larger or shared buffer)
  else if (ArrayBuffer.isView(audio))
    throw new SpeechFaceError(
      'UNSUPPORTED_INPUT',
      `bufferSource got a ${audio.constructor.name}: it takes the bytes of an encoded file (ArrayBuffer or ` +
        'Uint8Array); for PCM samples make an AudioBuffer (context.createBuffer, then copyToChannel) or use pushSource',
    );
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
  } else
    throw new SpeechFaceError(
      'UNSUPPORTED_INPUT',
      'bufferSource takes an AudioBuffer, ArrayBuffer, Uint8Array, Blob or URL',
    );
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
