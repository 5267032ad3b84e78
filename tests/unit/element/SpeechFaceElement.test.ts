// `<speech-face>` itself in Node, on the fake page of ./fakeDom.ts (its canvas has no WebGL): how it loads its avatar, and
// what it does when it cannot draw.
import { readFileSync } from 'node:fs';
import { VRMLoaderPlugin } from '@pixiv/three-vrm';
import { afterEach, describe, expect, it, vi } from 'vitest';
import type { GltfLoaderPluginFactory } from '../../../src/element/avatarGltf.ts';
import { SPEECHFACE_ERROR_FIXES, type SpeechFaceError } from '../../../src/errors.ts';
import { installFakeDom, nextEvent } from './fakeDom.ts';

vi.setConfig({ testTimeout: 30_000 });

const VRM_BYTES = readFileSync(new URL('../../fixtures/avatars/vrm1-face.vrm', import.meta.url));
/** Never fetched from the network: the test's fetch serves the fixture for it. */
const AVATAR_URL = 'https://avatars.example/ada.vrm';
const OTHER_AVATAR_URL = 'https://avatars.example/bob.vrm';

afterEach(() => {
  vi.restoreAllMocks();
  vi.unstubAllGlobals();
  vi.resetModules();
});

/**
 * A fetch that serves the VRM fixture, recording each request's URL and abort signal; a request for `stalledUrl`
 * never answers (it rejects only when aborted), as a download that is still running.
 */
function recordingFetch(stalledUrl?: string): { url: string; signal: AbortSignal | undefined }[] {
  const requests: { url: string; signal: AbortSignal | undefined }[] = [];
  vi.stubGlobal('fetch', async (input: RequestInfo | URL, init?: RequestInit) => {
    const request = input instanceof Request ? input : undefined;
    const url = request?.url ?? String(input);
    const signal = init?.signal ?? request?.signal ?? undefined;
    requests.push({ url, signal });
    if (url === stalledUrl)
      return new Promise<Response>((_, reject) =>
        signal?.addEventListener('abort', () => reject(new DOMException('aborted', 'AbortError'))),
      );
    return new Response(VRM_BYTES, { headers: { 'content-type': 'model/gltf-binary' } });
  });
  return requests;
}

async function createElement() {
  installFakeDom();
  vi.spyOn(console, 'warn').mockImplementation(() => {}); // three-vrm's and three's notes on the fixture
  vi.spyOn(console, 'error').mockImplementation(() => {}); // three's note that the canvas gave no WebGL context
  const { SpeechFaceElement } = await import('../../../src/element/SpeechFaceElement.ts');
  return new SpeechFaceElement();
}

const VRM_PLUGIN: GltfLoaderPluginFactory = (parser) => new VRMLoaderPlugin(parser);

describe('<speech-face> avatar loading', () => {
  it('downloads the avatar once when configure() gives loader plugins after the avatar attribute is set', async () => {
    const requests = recordingFetch();
    const element = await createElement();
    element.setAttribute('avatar', AVATAR_URL);
    // Without the plugin the VRM's morphs match nothing: the first face fails with NO_MORPH_TARGETS.
    const firstError = nextEvent<SpeechFaceError>(element, 'error', (error) => error.code === 'NO_MORPH_TARGETS');
    element.connectedCallback();
    await firstError;
    element.configure({ gltfLoaderPlugins: [VRM_PLUGIN] }); // rebuilds the face from the same file
    await vi.waitFor(() => expect(element.faps).toBeDefined(), { timeout: 20_000 });
    expect(requests.map((request) => request.url)).toEqual([AVATAR_URL]);
  });

  it('aborts the running download of an avatar that another avatar attribute replaced', async () => {
    const requests = recordingFetch(AVATAR_URL);
    const element = await createElement();
    element.configure({ gltfLoaderPlugins: [VRM_PLUGIN] });
    element.setAttribute('avatar', AVATAR_URL);
    element.connectedCallback();
    await vi.waitFor(() => expect(requests).toHaveLength(1));
    element.setAttribute('avatar', OTHER_AVATAR_URL);
    await vi.waitFor(() => expect(element.faps).toBeDefined(), { timeout: 20_000 });
    expect(requests.map((request) => request.url)).toEqual([AVATAR_URL, OTHER_AVATAR_URL]);
    expect(requests.map((request) => request.signal?.aborted)).toEqual([true, false]);
  });
});

describe('<speech-face> with an avatar it cannot load', () => {
  /** The first error other than the fake page's missing WebGL, with `fetch` answering every request by `respond`. */
  async function avatarError(respond: () => Response): Promise<SpeechFaceError> {
    vi.stubGlobal('fetch', async () => respond());
    const element = await createElement();
    const error = nextEvent<SpeechFaceError>(element, 'error', (reported) => reported.code !== 'WEBGL_UNAVAILABLE');
    element.setAttribute('avatar', AVATAR_URL);
    element.connectedCallback();
    return error;
  }

  it('fires AVATAR_LOAD_FAILED naming the URL and the HTTP status when the download fails', async () => {
    const reported = await avatarError(() => new Response('missing', { status: 404, statusText: 'Not Found' }));
    expect(reported.code).toBe('AVATAR_LOAD_FAILED');
    expect(reported.message).toContain(AVATAR_URL);
    expect(reported.message).toContain('HTTP 404');
    expect(reported.message).toContain(`Fix: ${SPEECHFACE_ERROR_FIXES.AVATAR_LOAD_FAILED}.`);
  });

  it('fires AVATAR_LOAD_FAILED when the file is not glTF', async () => {
    const reported = await avatarError(() => new Response(new Uint8Array([1, 2, 3, 4, 5, 6, 7, 8])));
    expect(reported.code).toBe('AVATAR_LOAD_FAILED');
    expect(reported.message).toMatch(/could not be loaded as glTF/);
  });
});

describe('<speech-face> without WebGL', () => {
  it('fires an error event with WEBGL_UNAVAILABLE, naming WebGL and the fix, instead of throwing', async () => {
    const element = await createElement();
    const error = nextEvent<SpeechFaceError>(element, 'error');
    expect(() => element.connectedCallback()).not.toThrow();
    const reported = await error;
    expect(reported.code).toBe('WEBGL_UNAVAILABLE');
    expect(reported.message).toMatch(/^WEBGL_UNAVAILABLE: <speech-face> could not create a WebGL 2 context/);
    expect(reported.message).toContain(`Fix: ${SPEECHFACE_ERROR_FIXES.WEBGL_UNAVAILABLE}.`);
  });

  it('still becomes ready with its face built, so speech and faps go on undrawn', async () => {
    const element = await createElement();
    const ready = nextEvent(element, 'statechange', (detail: { state: string }) => detail.state === 'ready');
    element.connectedCallback();
    await ready;
    expect(element.faps).toHaveLength(69);
  });
});
