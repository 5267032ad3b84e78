// What an input file is, from its first bytes (or its extension when they say nothing): to pick the reader, and to
// name the format in an error.

/** File extensions `speechface analyze` takes from a folder: audio, and video whose audio track it reads. */
export const AUDIO_FILE_EXTENSIONS = [
  '.wav',
  '.wave',
  '.mp3',
  '.ogg',
  '.oga',
  '.opus',
  '.flac',
  '.m4a',
  '.aac',
  '.mp4',
  '.m4v',
  '.mov',
  '.mkv',
  '.webm',
  '.avi',
  '.aif',
  '.aiff',
  '.wma',
] as const;

export function extensionOf(path: string): string {
  const name = path.slice(Math.max(path.lastIndexOf('/'), path.lastIndexOf('\\')) + 1);
  const dot = name.lastIndexOf('.');
  return dot <= 0 ? '' : name.slice(dot).toLowerCase();
}

const ascii = (bytes: Uint8Array, start: number, length: number): string =>
  String.fromCharCode(...bytes.subarray(start, start + length));

/** True when the file is for speechface's own WAV reader: a RIFF/RF64 header, or a `.wav` name. */
export function isWav(firstBytes: Uint8Array, path: string): boolean {
  const tag = ascii(firstBytes, 0, 4);
  return tag === 'RIFF' || tag === 'RF64' || ['.wav', '.wave'].includes(extensionOf(path));
}

/** A name for the format, for messages: "MP3 audio", "Ogg (Vorbis/Opus) audio", ... or "a .xyz file". */
export function describeFormat(firstBytes: Uint8Array, path: string): string {
  const b = firstBytes;
  if (ascii(b, 0, 3) === 'ID3' || (b[0] === 0xff && ((b[1] ?? 0) & 0xf6) === 0xf2)) return 'MP3 audio';
  if (b[0] === 0xff && ((b[1] ?? 0) & 0xf6) === 0xf0) return 'AAC (ADTS) audio';
  if (ascii(b, 0, 4) === 'OggS') return 'Ogg (Vorbis/Opus) audio';
  if (ascii(b, 0, 4) === 'fLaC') return 'FLAC audio';
  if (ascii(b, 4, 4) === 'ftyp') return 'MP4/M4A (AAC or ALAC) media';
  if (b[0] === 0x1a && b[1] === 0x45 && b[2] === 0xdf && b[3] === 0xa3) return 'Matroska/WebM media';
  if (ascii(b, 0, 4) === 'FORM') return 'AIFF audio';
  const extension = extensionOf(path);
  return extension ? `a ${extension} file` : 'a file of unknown format';
}
