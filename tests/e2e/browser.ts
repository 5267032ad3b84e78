// Shared helpers for the browser tests: Debian's Chromium driven by playwright-core (no downloaded browser),
// and a Vite server for the demo site, both on this machine only.
import { execFile } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, statSync } from 'node:fs';
import { createServer as createHttpServer, type OutgoingHttpHeaders } from 'node:http';
import type { AddressInfo } from 'node:net';
import { tmpdir } from 'node:os';
import { extname, join, normalize, resolve, sep } from 'node:path';
import { promisify } from 'node:util';
import { chromium, type Browser, type BrowserContext, type Page } from 'playwright-core';
import { createServer, type ViteDevServer } from 'vite';

/** The repository root. */
export const REPOSITORY_ROOT = resolve(new URL('../..', import.meta.url).pathname);

const CHROMIUM_CANDIDATES = ['/usr/bin/chromium', '/usr/bin/chromium-browser'];

export function chromiumPath(): string {
  const found = process.env.CHROMIUM_PATH ?? CHROMIUM_CANDIDATES.find((path) => existsSync(path));
  if (!found) throw new Error('Chromium not found: run `bash scripts/setup-system.sh` (installs Debian chromium)');
  return found;
}

export interface LaunchOptions {
  /** A WAV file (16-bit PCM) that the fake microphone plays in a loop. */
  fakeMicrophoneWav?: string;
  /** More Chromium flags, e.g. `--deny-permission-prompts`. */
  extraArgs?: string[];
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
  args.push(...(options.extraArgs ?? []));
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
    // No HMR and no file watcher: an edit to a source file while a test runs must not reload the page under it, and
    // watching the tree (training/.venv holds tens of thousands of files) costs seconds and can exhaust inotify.
    server: { port: 0, host: '127.0.0.1', hmr: false, watch: null },
    logLevel: 'error',
  });
  await server.listen();
  const address = server.resolvedUrls?.local[0];
  if (!address) throw new Error('the demo server did not report a local URL');
  return { url: address, server };
}

/** What a page did wrong: console errors, uncaught exceptions, requests to anywhere but `origin`. */
export interface PageProblems {
  errors: string[];
  foreignRequests: string[];
}

/** Starts recording a page's console errors, page errors and requests that leave `origin` (data: and blob: are local). */
export function watchPage(page: Page, origin: string): PageProblems {
  const problems: PageProblems = { errors: [], foreignRequests: [] };
  const allowed = new URL(origin).origin;
  page.on('console', (message) => {
    if (message.type() === 'error') problems.errors.push(message.text());
  });
  page.on('pageerror', (error) => problems.errors.push(String(error)));
  page.on('request', (request) => {
    const url = request.url();
    if (url.startsWith('data:') || url.startsWith('blob:')) return;
    if (new URL(url).origin !== allowed) problems.foreignRequests.push(url);
  });
  return problems;
}

const CONTENT_TYPES: Record<string, string> = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript; charset=utf-8',
  '.mjs': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8',
  '.json': 'application/json',
  '.wasm': 'application/wasm',
  '.onnx': 'application/octet-stream',
  '.glb': 'model/gltf-binary',
  '.svg': 'image/svg+xml',
  '.png': 'image/png',
  '.wav': 'audio/wav',
  '.mp4': 'video/mp4',
};

/**
 * A strict Content-Security-Policy for built pages: everything from the page's own origin only, no inline script or
 * style, no eval; WebAssembly needs 'wasm-unsafe-eval'. `blob:` media is for files the user picks.
 */
export const STRICT_CSP = [
  "default-src 'self'",
  "script-src 'self' 'wasm-unsafe-eval'",
  "style-src 'self'",
  "connect-src 'self'",
  "img-src 'self' data: blob:",
  "media-src 'self' blob:",
  "worker-src 'self'",
  "object-src 'none'",
  "base-uri 'none'",
  "frame-ancestors 'none'",
].join('; ');

export interface StaticServer {
  /** Base URL, ending in '/'. */
  url: string;
  /** Every path requested, in order. */
  requests: string[];
  /** The requested paths that were not found (404). */
  notFound: string[];
  close(): Promise<void>;
}

/**
 * Serves a built site (e.g. `dist-demo/`) from a tiny local HTTP server (node:http: no Vite, no rewriting), with
 * extra response headers on every response (e.g. a Content-Security-Policy). The site is at `mountPath` (default
 * '/'; e.g. '/some/sub/path/', as a static host serves a project's pages): paths outside it, and unknown paths, get
 * 404; folders get their index.html.
 */
export async function startStaticServer(
  root: string,
  headers: OutgoingHttpHeaders = {},
  mountPath = '/',
): Promise<StaticServer> {
  if (!mountPath.startsWith('/') || !mountPath.endsWith('/')) throw new Error(`mountPath ${mountPath}: use /…/`);
  const base = resolve(root);
  const requests: string[] = [];
  const notFound: string[] = [];
  const server = createHttpServer((request, response) => {
    const path = decodeURIComponent(new URL(request.url ?? '/', 'http://localhost').pathname);
    requests.push(path);
    let file = normalize(join(base, path.slice(mountPath.length - 1)));
    if (file !== base && !file.startsWith(base + sep)) {
      response.writeHead(403).end();
      return;
    }
    if (existsSync(file) && statSync(file).isDirectory()) file = join(file, 'index.html');
    if (!path.startsWith(mountPath) || !existsSync(file)) {
      notFound.push(path);
      response.writeHead(404, headers).end(`not found: ${path}`);
      return;
    }
    const type = CONTENT_TYPES[extname(file)] ?? 'application/octet-stream';
    response.writeHead(200, { ...headers, 'content-type': type, 'cache-control': 'no-store' });
    response.end(readFileSync(file));
  });
  await new Promise<void>((done) => server.listen(0, '127.0.0.1', done));
  const { port } = server.address() as AddressInfo;
  return {
    url: `http://127.0.0.1:${port}${mountPath}`,
    requests,
    notFound,
    close: () => new Promise<void>((done) => server.close(() => done())),
  };
}

/** Builds the demo site into `outDir` with `npm run build:demo` (scripts/build-demo.mjs, its checks included). */
export async function buildDemo(outDir: string): Promise<void> {
  await promisify(execFile)('npm', ['run', '--silent', 'build:demo', '--', '--out', outDir], { cwd: REPOSITORY_ROOT });
}

export type { Browser, Page };
