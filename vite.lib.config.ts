import { defineConfig } from 'vite';

// The npm package build: ESM into dist/, peer dependencies left to the user's bundler.
export default defineConfig({
  publicDir: false,
  build: {
    outDir: 'dist',
    emptyOutDir: true,
    sourcemap: true,
    minify: false,
    target: 'es2022',
    lib: {
      entry: { index: 'src/index.ts' },
      formats: ['es'],
    },
    rollupOptions: {
      external: [/^three(\/.*)?$/, /^onnxruntime-web(\/.*)?$/],
    },
  },
});
