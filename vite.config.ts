import { fileURLToPath } from 'node:url';
import { defineConfig } from 'vite';

// The demo site: sources in demo/, shipped models and assets in public/ (served at the site's root). Paths are
// relative to this file, so the config works from any working directory.
const here = (path: string): string => fileURLToPath(new URL(path, import.meta.url));

export default defineConfig({
  root: here('demo'),
  publicDir: here('public'),
  server: { host: '127.0.0.1', port: 5173, strictPort: false },
  preview: { host: '127.0.0.1', port: 4173 },
  build: { outDir: here('dist-demo'), emptyOutDir: true },
});
