// `npm run build`: the library bundle (Vite, library mode: vite.lib.config.ts) and its type declarations (tsc) into
// dist/, then a check that what a user's bundler needs is there: the entry, its types, and every file the code
// names with `new URL('./…', import.meta.url)` (the worklet, the default model; see docs/packaging.md).
import { execFileSync } from 'node:child_process';
import { existsSync, readFileSync, readdirSync, statSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { build } from 'vite';

const root = join(dirname(new URL(import.meta.url).pathname), '..');
const dist = join(root, 'dist');

await build({ configFile: join(root, 'vite.lib.config.ts'), logLevel: 'warn' });
execFileSync('npx', ['tsc', '-p', 'tsconfig.build.json'], { cwd: root, stdio: 'inherit' });

const missing = [
  'index.js',
  'index.d.ts',
  'features.js',
  'featuresEntry.d.ts',
  'element.js',
  'element/index.d.ts',
].filter((file) => !existsSync(join(dist, file)));
// Every chunk: the entries share their code through chunks, which name the assets.
const code = readdirSync(dist)
  .filter((file) => file.endsWith('.js'))
  .map((file) => readFileSync(join(dist, file), 'utf8'))
  .join('\n');
const assets = [...code.matchAll(/new URL\(\s*['"]\.\/([^'"?]+)(?:\?[^'"]*)?['"]\s*,\s*import\.meta\.url\s*\)/g)].map(
  (match) => match[1],
);
for (const asset of assets) if (!existsSync(join(dist, asset))) missing.push(asset);
if (missing.length > 0) {
  console.error(`build: dist/ lacks ${missing.join(', ')}`);
  process.exit(1);
}
const kilobytes = (file) => `${Math.round(statSync(join(dist, file)).size / 1024)} KiB`;
console.log(`build: dist/ written; index.js ${kilobytes('index.js')}`);
for (const asset of new Set(assets)) console.log(`build:   asset ${asset} (${kilobytes(asset)})`);
