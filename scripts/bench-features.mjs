// Runs scripts/bench-features.ts (TypeScript) on Node 20, which cannot strip types itself
// (`node --experimental-strip-types` needs Node ≥ 22.6): Vite's module runner transforms it.
// Usage: node scripts/bench-features.mjs   (prints the figures; takes about a minute)
import { runnerImport } from 'vite';

const { module } = await runnerImport(new URL('./bench-features.ts', import.meta.url).pathname, {
  configFile: false,
  logLevel: 'error',
});
await module.main();
