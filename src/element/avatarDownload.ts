// The avatar file's bytes, downloaded once per URL while the element shows that avatar: a rebuild of the face (new
// loader plugins from `configure()`, `idle` or reduced motion changed, even while the first download is still
// running) parses the same bytes again instead of fetching them again; another URL aborts the old URL's download.
import { SpeechFaceError } from '../errors.ts';

export class AvatarDownload {
  private current: { url: string; controller: AbortController; bytes: Promise<ArrayBuffer> } | undefined;

  /** The file at `url`: the download already started for it, else a new one (aborting the previous URL's). */
  bytes(url: string): Promise<ArrayBuffer> {
    if (this.current?.url === url) return this.current.bytes;
    this.abort();
    const controller = new AbortController();
    const bytes = download(url, controller.signal);
    const current = { url, controller, bytes };
    this.current = current;
    // A failed download is not kept: the next build tries again.
    bytes.catch(() => {
      if (this.current === current) this.current = undefined;
    });
    return bytes;
  }

  /** Aborts a running download and forgets the bytes (the element left the page, or shows no avatar). */
  abort(): void {
    this.current?.controller.abort();
    this.current = undefined;
  }
}

async function download(url: string, signal: AbortSignal): Promise<ArrayBuffer> {
  try {
    const response = await fetch(url, { signal });
    if (!response.ok) throw new Error(`HTTP ${response.status} ${response.statusText}`.trim());
    return await response.arrayBuffer();
  } catch (error) {
    throw new SpeechFaceError('AVATAR_LOAD_FAILED', `the avatar ${url} could not be downloaded (${String(error)})`, {
      cause: error,
    });
  }
}
