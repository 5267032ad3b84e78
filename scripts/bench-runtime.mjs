// Runs scripts/bench-runtime.ts (TypeScript) on Node 20 through Vite's module runner, like bench-features.mjs.
// Usage: node scripts/bench-runtime.mjs [runs]   (prints the figures; needs Debian's chromium, about two minutes)
//        node scripts/bench-runtime.mjs --thread-cost   (only the live path's cost per thread, scripts/bench-thread-cost.ts)
//        node scripts/bench-runtime.mjs --live [runs]   (only the live microphone latency, worker and main thread)
import { runnerImport } from 'vite';

const threadCostOnly = process.argv.includes('--thread-cost');
const liveOnly = process.argv.includes('--live');
const { module } = await runnerImport(new URL('./bench-runtime.ts', import.meta.url).pathname, {
  configFile: false,
  logLevel: 'error',
});
await module.main(Number(process.argv.find((arg, n) => n >= 2 && /^\d+$/.test(arg)) ?? 3), {
  threadCostOnly,
  liveOnly,
});
