// `npm run build:demo [-- --out DIR]`: the demo site (vite.config.ts) as static files in dist-demo/ (or DIR), for any
// static host: the page, its chunks, the capture worklet, onnxruntime-web's wasm, the models, avatars and samples,
// every URL relative so that it works from a sub-path. Then a check that what the page loads is there and that the
// page names nothing by an absolute path. The headers for threads (COOP/COEP) are in the README, "The demo site".
import { readdirSync, readFileSync, statSync } from 'node:fs';
import { dirname, join, relative, resolve } from 'node:path';
import { build } from 'vite';

const root = join(dirname(new URL(import.meta.url).pathname), '..');
const outFlag = process.argv.indexOf('--out');
if (outFlag >= 0 && !process.argv[outFlag + 1]) {
  console.error('build-demo: --out needs a folder, e.g. `npm run build:demo -- --out site/`');
  process.exit(2);
}
const outDir = resolve(outFlag >= 0 ? process.argv[outFlag + 1] : join(root, 'dist-demo'));

await build({ configFile: join(root, 'vite.config.ts'), logLevel: 'warn', build: { outDir, emptyOutDir: true } });

/** Every file under `folder`, relative to it, '/'-separated. */
function filesUnder(folder) {
  return readdirSync(folder, { recursive: true })
    .map(String)
    .filter((file) => statSync(join(folder, file)).isFile())
    .map((file) => file.split('\\').join('/'));
}

const files = filesUnder(outDir);
const required = [
  ['index.html', /^index\.html$/],
  ['the default model', /^models\/default\.json$/],
  ['the default model network', /^models\/default\.onnx$/],
  ['the capture worklet', /^assets\/captureWorklet-[\w-]+\.js$/],
  ["onnxruntime-web's wasm", /^assets\/ort-wasm-simd-threaded-[\w-]+\.wasm$/],
];
const problems = required.filter(([, pattern]) => !files.some((file) => pattern.test(file))).map(([name]) => name);
// A root-absolute src/href in the page would break the site under a sub-path.
const html = readFileSync(join(outDir, 'index.html'), 'utf8');
for (const match of html.matchAll(/\b(?:src|href)="(\/[^"]*)"/g)) problems.push(`index.html names ${match[1]}`);
if (problems.length > 0) {
  console.error(`build-demo: ${relative(process.cwd(), outDir) || '.'} lacks or breaks: ${problems.join('; ')}`);
  process.exit(1);
}
const megabytes = files.reduce((sum, file) => sum + statSync(join(outDir, file)).size, 0) / 2 ** 20;
console.log(`build-demo: ${files.length} files, ${megabytes.toFixed(1)} MiB in ${outDir}`);
