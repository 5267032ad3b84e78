// Runs scripts/bench-soak.ts (TypeScript) on Node 20 through Vite's module runner, like bench-features.mjs.
// Usage: node scripts/bench-soak.mjs [minutes]   (default 30; prints the figures; needs Debian's chromium)
import { runnerImport } from 'vite';

const { module } = await runnerImport(new URL('./bench-soak.ts', import.meta.url).pathname, {
  configFile: false,
  logLevel: 'error',
});
await module.main(Number(process.argv[2] ?? 30));
