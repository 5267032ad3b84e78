// The `<speech-face>` element from the packed package, as tests/e2e/package-install.test.ts runs it in its fresh app:
// a plain HTML page with an import map (README.md "One tag", no bundler), served over the app's node_modules, and a
// page of the Vite app built from it. One function drives either page and reports what the element did.
import { createHash } from 'node:crypto';
import { mkdtempSync, symlinkSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import type { Page } from 'playwright-core';
import { STRICT_CSP } from './browser.ts';
import { readmeCodeBlock } from './packageApp.ts';

const README_MARKER =
  '<!-- package-install.test.ts serves the next code block as a plain page, with node_modules beside it -->';

/** README.md's one-tag page: the first ```html block after the marker. */
export function readmeElementPage(): string {
  return readmeCodeBlock(README_MARKER, 'html');
}

/** Files added to the Vite app: a second page whose script imports the element (built by the app's vite.config.js). */
export const ELEMENT_APP_FILES: Record<string, string> = {
  'vite.config.js':
    "export default { build: { rollupOptions: { input: ['index.html', 'element.html', 'vrm.html'] } } };\n",
  'element.html':
    '<!doctype html>\n<html><head><meta charset="utf-8"><title>element</title><link rel="icon" href="data:,"></head>' +
    '<body><speech-face label="The test face"></speech-face><script type="module" src="./element.js"></script></body></html>\n',
  'element.js': "import 'speechface/element';\n",
  // A VRM avatar given three-vrm's loader plugin after the element has started loading it (the plugin rebuilds it);
  // the page records the widest influence of the VRM's own aa morph (MTH_A), which only vrm.update() writes.
  'vrm.html':
    '<!doctype html>\n<html><head><meta charset="utf-8"><title>vrm</title><link rel="icon" href="data:,"></head>' +
    '<body><speech-face label="The VRM face" avatar="/vrm1-face.vrm"></speech-face><script type="module" src="./vrm.js"></script></body></html>\n',
  'vrm.js': `import { VRMLoaderPlugin } from '@pixiv/three-vrm';
import 'speechface/element';
const vrmPlugin = (parser) => {
  const plugin = new VRMLoaderPlugin(parser);
  const afterRoot = plugin.afterRoot.bind(plugin);
  plugin.afterRoot = async (gltf) => {
    await afterRoot(gltf);
    window.__vrm = gltf.userData.vrm;
  };
  return plugin;
};
document.querySelector('speech-face').configure({ gltfLoaderPlugins: [vrmPlugin] });
window.__widestAa = 0;
const watch = () => {
  window.__vrm?.scene.traverse((object) => {
    const index = object.morphTargetDictionary?.MTH_A;
    if (index !== undefined) window.__widestAa = Math.max(window.__widestAa, object.morphTargetInfluences[index]);
  });
  requestAnimationFrame(watch);
};
requestAnimationFrame(watch);
`,
};

/**
 * A folder holding the README's page as index.html and `wav` as hello.wav, with `nodeModules` linked beside them,
 * and the CSP it is served under: STRICT_CSP with the hashes of the page's inline scripts (the import map too).
 */
export function plainElementSite(nodeModules: string, wav: Uint8Array): { root: string; csp: string } {
  const root = mkdtempSync(join(tmpdir(), 'speechface-plain-'));
  const html = readmeElementPage();
  writeFileSync(join(root, 'index.html'), html);
  writeFileSync(join(root, 'hello.wav'), wav);
  writeFileSync(join(root, 'favicon.ico'), new Uint8Array(0)); // what the browser asks for by itself
  symlinkSync(nodeModules, join(root, 'node_modules'), 'dir');
  const hashes = [...html.matchAll(/<script[^>]*>([\s\S]*?)<\/script>/g)]
    .filter((match) => match[1]!.trim() !== '')
    .map((match) => `'sha256-${createHash('sha256').update(match[1]!).digest('base64')}'`);
  const csp = STRICT_CSP.replace("script-src 'self'", `script-src 'self' ${hashes.join(' ')}`);
  return { root, csp };
}

/** What one speech did on the page. */
export interface ElementRun {
  /** role and aria-label of the element, and whether its canvas can take focus. */
  role: string | null;
  label: string | null;
  canvasFocusable: boolean;
  /** The element's state at rest, before speaking. */
  stateBefore: string;
  /** Head rotation FAPs 48-50 over 20 frames at rest: how far they moved (0 with idle life off), 1e-5 rad. */
  restingHeadMotion: number;
  /** Events in the order they came: `speechstart`, `speechend`, `state:…`, `error:…`, and `played` (speak resolved). */
  events: string[];
  /** What `speak()` resolved to, when the test called it (undefined otherwise). */
  played: boolean | undefined;
  /** Widest mouth opening while speaking, MNS/1024: FAP 3 (open_jaw) − FAP 4 − FAP 5 (lip displacements). */
  widestMouth: number;
}

/** How a run speaks: the page's own button, `el.speak(url)`, or the file's samples through `el.tts` in 0.1 s chunks. */
export type SpeakBy = { clickSelector: string } | { url: string } | { ttsUrl: string };

/**
 * Waits for the element's face, then speaks as `how` says, and watches its events and mouth until it is back to
 * 'ready'.
 */
export async function runSpeakingElement(page: Page, how: SpeakBy): Promise<ElementRun> {
  await page.waitForFunction(() => document.querySelector('speech-face')?.getAttribute('aria-label') !== null);
  await page.waitForFunction(
    () => (document.querySelector('speech-face') as { state?: string } | null)?.state === 'ready',
    undefined,
    { timeout: 60_000 },
  );
  const before = await page.evaluate(async () => {
    const element = document.querySelector('speech-face') as unknown as TestElement;
    const canvas = element.shadowRoot!.querySelector('canvas')!;
    canvas.focus();
    const head: number[][] = [];
    for (let frame = 0; frame < 20; frame += 1) {
      await new Promise((resolve) => requestAnimationFrame(resolve));
      head.push([48, 49, 50].map((fap) => element.faps![fap]!));
    }
    const motion = Math.max(
      ...[0, 1, 2].map((i) => Math.max(...head.map((h) => h[i]!)) - Math.min(...head.map((h) => h[i]!))),
    );
    const page = window as unknown as { __events?: string[] };
    if (page.__events) page.__events.length = 0;
    else {
      const events: string[] = (page.__events = []);
      element.addEventListener('speechstart', () => events.push('speechstart'));
      element.addEventListener('speechend', () => events.push('speechend'));
      element.addEventListener('statechange', (event) => events.push(`state:${(event as CustomEvent).detail.state}`));
      element.addEventListener('error', (event) =>
        events.push(`error:${(event as unknown as CustomEvent).detail.message}`),
      );
    }
    return {
      role: element.getAttribute('role'),
      label: element.getAttribute('aria-label'),
      canvasFocusable: element.shadowRoot!.activeElement === canvas,
      stateBefore: element.state,
      restingHeadMotion: motion,
    };
  });
  const watching = page.evaluate(async () => {
    const element = document.querySelector('speech-face') as unknown as TestElement;
    const events = (window as unknown as { __events: string[] }).__events;
    // Until it has spoken and is back at 'ready' (a condition; the 60 s guard only ends a face that never speaks).
    let widest = 0;
    const end = performance.now() + 60_000;
    while (!(events.includes('speechend') && element.state === 'ready') && performance.now() < end) {
      const faps = element.faps!;
      widest = Math.max(widest, faps[3]! - faps[4]! - faps[5]!);
      await new Promise((resolve) => requestAnimationFrame(resolve));
    }
    return widest;
  });
  let played: boolean | undefined;
  if ('clickSelector' in how) await page.click(how.clickSelector);
  else if ('url' in how)
    played = await page.evaluate(async (url) => {
      const element = document.querySelector('speech-face') as unknown as TestElement;
      const result = await element.speak(url);
      (window as unknown as { __events: string[] }).__events.push('played');
      return result;
    }, how.url);
  else
    await page.evaluate(async (url) => {
      const element = document.querySelector('speech-face') as unknown as TestElement;
      const decoder = new OfflineAudioContext(1, 1, 16_000); // decodes and resamples to 16 kHz
      const samples = (await decoder.decodeAudioData(await (await fetch(url)).arrayBuffer())).getChannelData(0);
      for (let start = 0; start < samples.length; start += 1600)
        await element.tts.append(samples.slice(start, start + 1600), 16_000);
      await element.tts.flush();
    }, how.ttsUrl);
  const widestMouth = await watching;
  const events = await page.evaluate(() => (window as unknown as { __events: string[] }).__events.slice());
  return { ...before, events, played, widestMouth };
}

/** Sets the element's `avatar` and waits until it shows it (a new face: `el.faps` is another array), or 30 s. */
export async function showAvatar(page: Page, url: string): Promise<{ shown: boolean }> {
  return page.evaluate(async (avatar) => {
    const element = document.querySelector('speech-face') as unknown as TestElement;
    const before = element.faps;
    element.avatar = avatar;
    const end = performance.now() + 30_000;
    while (element.faps === before && performance.now() < end) await new Promise((r) => setTimeout(r, 20));
    return { shown: element.faps !== before };
  }, url);
}

/** `el.listen()` to the (fake) microphone until the mouth opens wide (or 30 s), then `el.stop()`. */
export async function listenAndStop(
  page: Page,
): Promise<{ stateListening: string; widestMouth: number; stateAfter: string; errors: string[] }> {
  return page.evaluate(async () => {
    const element = document.querySelector('speech-face') as unknown as TestElement;
    const events = (window as unknown as { __events: string[] }).__events;
    events.length = 0;
    await element.listen();
    const stateListening = element.state;
    let widest = 0;
    const end = performance.now() + 30_000;
    while (widest <= 40 && performance.now() < end) {
      const faps = element.faps!;
      widest = Math.max(widest, faps[3]! - faps[4]! - faps[5]!);
      await new Promise((resolve) => requestAnimationFrame(resolve));
    }
    await element.stop();
    return {
      stateListening,
      widestMouth: widest,
      stateAfter: element.state,
      errors: events.filter((event) => event.startsWith('error:')),
    };
  });
}

/**
 * WebGL draw calls of the element's canvas over 10 animation frames: on screen, after it is moved out of the
 * viewport (once the IntersectionObserver has told it: the first run of 10 frames without a draw, within 120
 * frames), and back on screen.
 */
export async function drawsOnAndOffScreen(page: Page): Promise<{ onScreen: number; offScreen: number; back: number }> {
  return page.evaluate(async () => {
    const element = document.querySelector('speech-face') as unknown as TestElement;
    const gl = element.shadowRoot!.querySelector('canvas')!.getContext('webgl2')!;
    let draws = 0;
    for (const name of ['drawArrays', 'drawElements', 'drawArraysInstanced', 'drawElementsInstanced'] as const) {
      const original = gl[name].bind(gl) as (...args: unknown[]) => void;
      (gl as unknown as Record<string, unknown>)[name] = (...args: unknown[]) => {
        draws += 1;
        original(...args);
      };
    }
    const frame = (): Promise<unknown> => new Promise((resolve) => requestAnimationFrame(resolve));
    const drawsOver = async (frames: number): Promise<number> => {
      const start = draws;
      for (let i = 0; i < frames; i += 1) await frame();
      return draws - start;
    };
    const onScreen = await drawsOver(10);
    element.style.marginTop = `${window.innerHeight * 3}px`;
    let offScreen = -1;
    for (let tries = 0; tries < 12 && offScreen !== 0; tries += 1) offScreen = await drawsOver(10);
    element.style.marginTop = '';
    let back = 0;
    for (let tries = 0; tries < 12 && back === 0; tries += 1) back = await drawsOver(10);
    return { onScreen, offScreen, back };
  });
}

/** What removing the element left: its state, the runtime's, its AudioContext's, the WebGL context, its children. */
export interface ElementRelease {
  state: string;
  runtime: string;
  audio: string;
  glLost: boolean;
  children: number;
}

/** Removes the element from the page and reports what it released. */
export async function removeElement(page: Page): Promise<ElementRelease> {
  return page.evaluate(async () => {
    const element = document.querySelector('speech-face') as unknown as TestElement;
    const runtime = element.runtime!;
    const gl = element.shadowRoot!.querySelector('canvas')!.getContext('webgl2')!;
    element.remove();
    // Until the AudioContext has closed (it closes after the runtime's disposal), or 10 s.
    const end = performance.now() + 10_000;
    while (runtime.context.state !== 'closed' && performance.now() < end) await new Promise((r) => setTimeout(r, 20));
    return {
      state: element.state,
      runtime: runtime.state,
      audio: runtime.context.state,
      glLost: gl.isContextLost(),
      children: element.shadowRoot!.childElementCount,
    };
  });
}

interface TestElement extends HTMLElement {
  state: string;
  avatar: string | null;
  faps: Float32Array | undefined;
  runtime: { state: string; context: AudioContext } | undefined;
  tts: { append(samples: Float32Array, sampleRateHz: number): Promise<void>; flush(): Promise<void> };
  speak(audio: string): Promise<boolean>;
  listen(): Promise<void>;
  stop(): Promise<void>;
}
