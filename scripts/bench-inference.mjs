// Runs scripts/bench-inference.ts (TypeScript) on Node 20 through Vite's module runner, like bench-runtime.mjs.
// Usage: node scripts/bench-inference.mjs [node|chromium|both]   (prints the figures; Chromium needs Debian's chromium)
import { runnerImport } from 'vite';

const { module } = await runnerImport(new URL('./bench-inference.ts', import.meta.url).pathname, {
  configFile: false,
  logLevel: 'error',
});
await module.main(process.argv[2] ?? 'both');
