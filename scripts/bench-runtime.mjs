// Runs scripts/bench-runtime.ts (TypeScript) on Node 20 through Vite's module runner, like bench-features.mjs.
// Usage: node scripts/bench-runtime.mjs [runs]   (prints the figures; needs Debian's chromium, about a minute)
import { runnerImport } from 'vite';

const { module } = await runnerImport(new URL('./bench-runtime.ts', import.meta.url).pathname, {
  configFile: false,
  logLevel: 'error',
});
await module.main(Number(process.argv[2] ?? 3));
