import { existsSync, readFileSync } from 'node:fs';
import { basename, dirname, relative, resolve, sep } from 'node:path';
import { build, defineConfig, type Plugin, type Rolldown } from 'vite';

// The npm package build: ESM into dist/, peer dependencies left to the user's bundler. How src/ names its assets,
// and why, is in docs/packaging.md.

const ROOT = dirname(new URL(import.meta.url).pathname);
const PUBLIC_DIR = resolve(ROOT, 'public');
const WORKLET_QUERY = '?worker&url';
const WORKLET_PREFIX = '\0speechface-worklet:';
/** Stands for "the URL of this file in dist/" until the chunk is rendered, out of reach of Vite's asset plugin. */
const PLACEHOLDER = '__speechfaceShippedAssetUrl__';
const LITERAL_URL = /new URL\(\s*(['"])([^'"`]+)\1\s*,\s*import\.meta\.url\s*\)/g;
/** `new Worker(new URL('./x.ts', import.meta.url)`: a module worker of src/ (the analysis worker). */
const WORKER_URL = /new Worker\(\s*new URL\(\s*(['"])(\.\.?\/[^'"`]+\.ts)\1\s*,\s*import\.meta\.url\s*\)/g;
const WORKER_PLACEHOLDER = '__speechfaceWorkerUrl__';

/** Bundles `entry` alone into one ES module (what a worklet or worker loads), `external` left as imports. */
async function bundleAlone(entry: string, fileName: string, external: RegExp[] = []): Promise<string> {
  const result = await build({
    configFile: false,
    logLevel: 'warn',
    build: {
      write: false,
      minify: false,
      target: 'es2022',
      lib: { entry, formats: ['es'], fileName: () => fileName },
      rollupOptions: { external },
    },
  });
  const outputs = (Array.isArray(result) ? result : [result]) as Rolldown.RolldownOutput[];
  const chunks = outputs.flatMap((output) => output.output).filter((item) => item.type === 'chunk');
  if (chunks.length !== 1 || !chunks[0]) throw new Error(`${entry} must bundle into one file`);
  return chunks[0].code;
}

/**
 * Library mode would inline `new URL('x', import.meta.url)` files as data: URLs and give `?worker&url` an absolute
 * path. Instead: files under public/ are copied to the same path under dist/, the worklet and the analysis worker are
 * bundled alone into dist/NAME.js, and the code gets `new URL('./PATH?no-inline', import.meta.url)`, which the user's
 * bundler finds (and Vite, told `?no-inline`, keeps as a file: a strict CSP forbids data: scripts); the worker keeps
 * `new Worker(new URL('./NAME.js', import.meta.url)`, which the user's bundler bundles as a worker.
 */
function shippedAssets(): Plugin {
  return {
    name: 'speechface:shipped-assets',
    enforce: 'pre',
    resolveId(source, importer) {
      if (!source.endsWith(WORKLET_QUERY) || !importer) return null;
      return WORKLET_PREFIX + resolve(dirname(importer), source.slice(0, -WORKLET_QUERY.length));
    },
    async load(id) {
      if (!id.startsWith(WORKLET_PREFIX)) return null;
      const entry = id.slice(WORKLET_PREFIX.length);
      const fileName = basename(entry).replace(/\.ts$/, '.js');
      this.emitFile({ type: 'asset', fileName, source: await bundleAlone(entry, fileName) });
      return `export default ${PLACEHOLDER}(${JSON.stringify(fileName)}).href;`;
    },
    async transform(code, id) {
      if (!/\.[cm]?[jt]s$/.test(id) || id.includes(`${sep}node_modules${sep}`)) return null;
      let changed = false;
      // A module worker: bundled alone into dist/NAME.js with onnxruntime-web left as an import, and kept as
      // `new Worker(new URL('./NAME.js', import.meta.url)`, which the user's bundler bundles as a worker entry
      // (resolving onnxruntime-web and emitting its wasm); inlined here, its wasm would be a 40 MB data: URL.
      let withWorkers = code;
      for (const [whole, , path] of code.matchAll(WORKER_URL)) {
        const entry = resolve(dirname(id), path!);
        const fileName = basename(entry).replace(/\.ts$/, '.js');
        this.emitFile({
          type: 'asset',
          fileName,
          source: await bundleAlone(entry, fileName, [/^onnxruntime-web(\/.*)?$/]),
        });
        withWorkers = withWorkers.replace(whole, `new Worker(${WORKER_PLACEHOLDER}(${JSON.stringify(fileName)})`);
        changed = true;
      }
      const rewritten = withWorkers.replace(LITERAL_URL, (whole, _quote: string, path: string) => {
        const file = resolve(dirname(id), path);
        if (!file.startsWith(PUBLIC_DIR + sep)) return whole;
        if (!existsSync(file)) this.error(`${relative(ROOT, id)} names ${relative(ROOT, file)}, which does not exist`);
        const fileName = relative(PUBLIC_DIR, file).split(sep).join('/');
        this.emitFile({ type: 'asset', fileName, source: readFileSync(file) });
        changed = true;
        return `${PLACEHOLDER}(${JSON.stringify(fileName)})`;
      });
      return changed ? { code: rewritten, map: null } : null;
    },
    renderChunk(code) {
      const placeholder = new RegExp(`${PLACEHOLDER}\\("([^"]+)"\\)`, 'g');
      const worker = new RegExp(`${WORKER_PLACEHOLDER}\\("([^"]+)"\\)`, 'g');
      if (!placeholder.test(code) && !worker.test(code)) return null;
      return code
        .replace(placeholder, (_whole, fileName: string) => `new URL('./${fileName}?no-inline', import.meta.url)`)
        .replace(worker, (_whole, fileName: string) => `new URL('./${fileName}', import.meta.url)`);
    },
  };
}

export default defineConfig({
  publicDir: false,
  plugins: [shippedAssets()],
  build: {
    outDir: 'dist',
    emptyOutDir: true,
    sourcemap: true,
    minify: false,
    target: 'es2022',
    lib: {
      entry: {
        index: 'src/index.ts',
        features: 'src/featuresEntry.ts',
        element: 'src/element/index.ts',
        cli: 'src/cli/index.ts',
      },
      formats: ['es'],
    },
    rollupOptions: {
      external: [/^three(\/.*)?$/, /^onnxruntime-web(\/.*)?$/, /^node:/],
    },
  },
});
