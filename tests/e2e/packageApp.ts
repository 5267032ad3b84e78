// A fresh app that uses the packed package, as a newcomer would: `npm pack` the repository, install the tarball
// into an empty folder with vite and three from the npm cache only (offline), build it with vite. Used by
// tests/e2e/package-install.test.ts.
import { execFileSync } from 'node:child_process';
import { mkdirSync, mkdtempSync, readdirSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { REPOSITORY_ROOT } from './browser.ts';

export interface PackageApp {
  /** The app's folder; its build is in `dist/`. */
  dir: string;
  /** The tarball `npm pack` made. */
  tarball: string;
  /** Files in the tarball, relative to the package root (e.g. 'dist/index.js'). */
  packedFiles: string[];
}

function run(command: string, args: string[], cwd: string): string {
  return execFileSync(command, args, {
    cwd,
    encoding: 'utf8',
    stdio: ['ignore', 'pipe', 'pipe'],
    env: { ...process.env, npm_config_audit: 'false', npm_config_fund: 'false', npm_config_update_notifier: 'false' },
    maxBuffer: 64 * 1024 * 1024,
  });
}

/** `npm run build`, then `npm pack` into a temporary folder (its prepack build skipped: it just ran). */
export function packRepository(): { tarball: string; packedFiles: string[] } {
  run('npm', ['run', 'build'], REPOSITORY_ROOT);
  const destination = mkdtempSync(join(tmpdir(), 'speechface-pack-'));
  const command = ['pack', '--json', '--ignore-scripts', '--pack-destination', destination];
  const report = JSON.parse(run('npm', command, REPOSITORY_ROOT)) as {
    filename: string;
    files: { path: string }[];
  }[];
  const packed = report[0];
  if (!packed) throw new Error('npm pack reported no tarball');
  return { tarball: join(destination, packed.filename), packedFiles: packed.files.map((file) => file.path) };
}

/**
 * Creates an app in a temporary folder from `files` (path → content; index.html and main.js at least, public/ for
 * static files), installs the tarball with vite, three and onnxruntime-web offline, and builds it with vite.
 */
export function createPackageApp(files: Record<string, string | Uint8Array>): PackageApp {
  const { tarball, packedFiles } = packRepository();
  const dir = mkdtempSync(join(tmpdir(), 'speechface-app-'));
  writeFileSync(
    join(dir, 'package.json'),
    JSON.stringify({ name: 'speechface-fresh-app', private: true, type: 'module' }, null, 2),
  );
  for (const [path, content] of Object.entries(files)) {
    mkdirSync(join(dir, path, '..'), { recursive: true });
    writeFileSync(join(dir, path), content);
  }
  run('npm', ['install', '--offline', '--no-audit', '--no-fund', tarball, 'vite', 'three', 'onnxruntime-web'], dir);
  run(join(dir, 'node_modules', '.bin', 'vite'), ['build', '--logLevel', 'error'], dir);
  return { dir, tarball, packedFiles };
}

/** Every file under `dir`, relative to it, '/'-separated. */
export function listFiles(dir: string, prefix = ''): string[] {
  return readdirSync(join(dir, prefix), { withFileTypes: true }).flatMap((entry) =>
    entry.isDirectory() ? listFiles(dir, join(prefix, entry.name)) : [join(prefix, entry.name).split('\\').join('/')],
  );
}
