// Runs scripts/bench-soak.ts (TypeScript) on Node 20 through Vite's module runner, like bench-features.mjs.
// Usage: node scripts/bench-soak.mjs [minutes] [--worker]   (default 30; prints the figures; needs Debian's chromium)
// `npm run bench:soak -- --worker`: the analysis Worker's live path instead of pushSource on the main thread.
import { runnerImport } from 'vite';

const { module } = await runnerImport(new URL('./bench-soak.ts', import.meta.url).pathname, {
  configFile: false,
  logLevel: 'error',
});
const args = process.argv.slice(2);
const minutes = Number(args.find((arg) => !arg.startsWith('--')) ?? 30);
await (args.includes('--worker') ? module.mainWorker(minutes) : module.main(minutes));
