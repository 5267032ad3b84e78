// Shared helpers for the browser tests: Debian's Chromium driven by playwright-core (no downloaded browser),
// and a Vite server for the demo site, both on this machine only.
import { existsSync, mkdtempSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { chromium, type Browser, type BrowserContext } from 'playwright-core';
import { createServer, type ViteDevServer } from 'vite';

const CHROMIUM_CANDIDATES = ['/usr/bin/chromium', '/usr/bin/chromium-browser'];

export function chromiumPath(): string {
  const found = process.env.CHROMIUM_PATH ?? CHROMIUM_CANDIDATES.find((path) => existsSync(path));
  if (!found) throw new Error('Chromium not found: run `bash scripts/setup-system.sh` (installs Debian chromium)');
  return found;
}

export interface LaunchOptions {
  /** A WAV file (16-bit PCM) that the fake microphone plays in a loop. */
  fakeMicrophoneWav?: string;
}

/** Launches headless Chromium with a fresh profile, networking features off, WebGL via SwiftShader. */
export async function launchChromium(
  options: LaunchOptions = {},
): Promise<{ browser: BrowserContext; close(): Promise<void> }> {
  const args = [
    '--headless',
    '--no-sandbox',
    '--disable-gpu',
    '--disable-quic',
    '--no-first-run',
    '--disable-background-networking',
    '--disable-component-update',
    '--disable-sync',
    '--enable-unsafe-swiftshader',
    '--autoplay-policy=no-user-gesture-required',
  ];
  if (options.fakeMicrophoneWav) {
    args.push(
      '--use-fake-ui-for-media-stream',
      '--use-fake-device-for-media-stream',
      `--use-file-for-fake-audio-capture=${options.fakeMicrophoneWav}`,
    );
  }
  const userDataDir = mkdtempSync(join(tmpdir(), 'speechface-chromium-'));
  const browser = await chromium.launchPersistentContext(userDataDir, {
    executablePath: chromiumPath(),
    headless: true,
    args,
    viewport: { width: 1000, height: 800 },
  });
  return { browser, close: () => browser.close() };
}

/** Starts the demo site's Vite dev server on a free local port. */
export async function startDemoServer(): Promise<{ url: string; server: ViteDevServer }> {
  const server = await createServer({
    configFile: new URL('../../vite.config.ts', import.meta.url).pathname,
    server: { port: 0, host: '127.0.0.1' },
    logLevel: 'error',
  });
  await server.listen();
  const address = server.resolvedUrls?.local[0];
  if (!address) throw new Error('the demo server did not report a local URL');
  return { url: address, server };
}

export type { Browser };
