import { fileURLToPath } from 'node:url';
import { defineConfig } from 'vite';

// The demo site: sources in demo/, shipped models and assets in public/ (served at the site's root). Paths are
// relative to this file, so the config works from any working directory. `base: './'` makes every URL of the build
// relative (the page, its chunks, the worklet, onnxruntime-web's wasm, the models), so the built folder works from
// any path of any static host (`npm run build:demo`, scripts/build-demo.mjs); the dev server still serves at '/'.
const here = (path: string): string => fileURLToPath(new URL(path, import.meta.url));

export default defineConfig({
  root: here('demo'),
  publicDir: here('public'),
  base: './',
  server: { host: '127.0.0.1', port: 5173, strictPort: false },
  preview: { host: '127.0.0.1', port: 4173 },
  build: {
    outDir: here('dist-demo'),
    emptyOutDir: true,
    // The page's chunk is three.js and the library (about 0.75 MB, 0.2 MB gzipped).
    chunkSizeWarningLimit: 1000,
    rolldownOptions: {
      output: {
        // onnxruntime-web in a chunk of its own: on a cross-origin isolated page its threads are workers that load
        // the module holding onnxruntime-web (`new Worker(import.meta.url)`); in the page's chunk they would run the
        // whole demo, fail on `document` and leave the runtime waiting for them.
        codeSplitting: { groups: [{ name: 'onnxruntime-web', test: /[\\/]node_modules[\\/]onnxruntime-web[\\/]/ }] },
      },
    },
  },
});
