// A fresh app that uses the packed package, as a newcomer would: `npm pack` the repository, install the tarball
// into an empty folder with vite, three and onnxruntime-web, build it with vite. Used by
// tests/e2e/package-install.test.ts; tests/e2e/package-webpack.test.ts installs without vite (installPackageApp)
// and builds with webpack.
//
// The app's vite, three and onnxruntime-web are pinned to the exact versions of the project's own lockfile and
// installed with `--prefer-offline`: from the npm cache when it has them, else from the registry. An `--offline`
// install of bare names only works on a cache that happens to hold their registry metadata (a cache filled by
// `npm install` from a lockfile holds tarballs only), so it failed on every fresh machine.
import { execFileSync } from 'node:child_process';
import { mkdirSync, mkdtempSync, readFileSync, readdirSync, writeFileSync } from 'node:fs';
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

/** The app's own dependencies, each at the exact version of the project's package-lock.json. */
/** @pixiv/three-vrm: the optional peer a VRM page passes to `<speech-face>` as its glTF loader plugin. */
const APP_DEPENDENCIES = ['vite', 'three', 'onnxruntime-web', '@pixiv/three-vrm'] as const;

/** `name@version` for each of `names`, the version read from the project's package-lock.json. */
export function lockedVersions(names: readonly string[]): string[] {
  const lock = JSON.parse(readFileSync(join(REPOSITORY_ROOT, 'package-lock.json'), 'utf8')) as {
    packages?: Record<string, { version?: string }>;
  };
  return names.map((name) => {
    const version = lock.packages?.[`node_modules/${name}`]?.version;
    if (!version) throw new Error(`package-lock.json has no node_modules/${name}: run npm install in the repository`);
    return `${name}@${version}`;
  });
}

/**
 * Creates an app in a temporary folder from `files` (path → content; index.html and main.js at least, public/ for
 * static files), installs the tarball with vite, three and onnxruntime-web (the lockfile's versions), and builds it with vite.
 */
export function createPackageApp(files: Record<string, string | Uint8Array>): PackageApp {
  const app = installPackageApp(files, APP_DEPENDENCIES);
  run(join(app.dir, 'node_modules', '.bin', 'vite'), ['build', '--logLevel', 'error'], app.dir);
  return app;
}

/**
 * Packs the repository, creates an app in a temporary folder from `files` (path → content) and installs the tarball
 * into it with `dependencies` at the lockfile's versions; builds nothing.
 */
export function installPackageApp(
  files: Record<string, string | Uint8Array>,
  dependencies: readonly string[],
): PackageApp {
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
  const install = ['install', '--prefer-offline', '--no-audit', '--no-fund', tarball, ...lockedVersions(dependencies)];
  run('npm', install, dir);
  return { dir, tarball, packedFiles };
}

/** Every file under `dir`, relative to it, '/'-separated. */
export function listFiles(dir: string, prefix = ''): string[] {
  return readdirSync(join(dir, prefix), { withFileTypes: true }).flatMap((entry) =>
    entry.isDirectory() ? listFiles(dir, join(prefix, entry.name)) : [join(prefix, entry.name).split('\\').join('/')],
  );
}

/** The first ```LANGUAGE code block after `marker` (an HTML comment) in README.md: what a test runs of it. */
export function readmeCodeBlock(marker: string, language: 'js' | 'html'): string {
  const readme = readFileSync(join(REPOSITORY_ROOT, 'README.md'), 'utf8');
  const start = readme.indexOf(marker);
  if (start < 0) throw new Error(`README.md has no "${marker}"`);
  const match = new RegExp('```' + language + '\\n([\\s\\S]*?)```').exec(readme.slice(start));
  if (!match?.[1]) throw new Error(`README.md has no \`\`\`${language} block after "${marker}"`);
  return match[1];
}
