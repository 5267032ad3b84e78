// Runs scripts/bench-runtime.ts (TypeScript) on Node 20 through Vite's module runner, like bench-features.mjs.
// Usage: node scripts/bench-runtime.mjs [runs]   (prints the figures; needs Debian's chromium, about two minutes)
//        node scripts/bench-runtime.mjs --thread-cost   (only the live path's cost per thread, scripts/bench-thread-cost.ts)
//        node scripts/bench-runtime.mjs --live [runs]   (only the live microphone latency, worker and main thread)
//        node scripts/bench-runtime.mjs --worker-profile [runs] [--v8 | --no-profile] [--worklet]   (where the
//          analysis Worker's CPU goes: Linux perf's CPU samples, or a V8 CPU profile; scripts/bench-worker-profile.ts)
//        node scripts/bench-runtime.mjs --compare DIR [runs] [--worklet]   (the live path's CPU per thread, this
//          tree against the tree in DIR, interleaved; scripts/bench-compare-live.ts)
import { runnerImport } from 'vite';

const threadCostOnly = process.argv.includes('--thread-cost');
const runs = Number(process.argv.find((arg, n) => n >= 2 && /^\d+$/.test(arg)) ?? 3);
const liveCapture = process.argv.includes('--worklet') ? 'worklet' : 'auto';
const load = (path) => runnerImport(new URL(path, import.meta.url).pathname, { configFile: false, logLevel: 'error' });
if (process.argv.includes('--worker-profile')) {
  const { module } = await load('./bench-worker-profile.ts');
  const profiler = process.argv.includes('--v8') ? 'v8' : process.argv.includes('--no-profile') ? 'none' : 'perf';
  const profiles = await module.profileWorker({ rounds: runs, liveCapture, profiler });
  for (const line of module.formatWorkerProfile(profiles)) console.log(line);
  process.exit(0);
}
const compare = process.argv.indexOf('--compare');
if (compare >= 0) {
  const { module } = await load('./bench-compare-live.ts');
  const mode = liveCapture === 'worklet' ? 'worker-worklet' : 'worker-track';
  for (const line of module.formatComparison(
    await module.compareLive(process.argv[compare + 1], { rounds: runs, mode }),
  ))
    console.log(line);
  process.exit(0);
}
const liveOnly = process.argv.includes('--live');
const { module } = await runnerImport(new URL('./bench-runtime.ts', import.meta.url).pathname, {
  configFile: false,
  logLevel: 'error',
});
await module.main(runs, {
  threadCostOnly,
  liveOnly,
});
