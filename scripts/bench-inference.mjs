// Runs scripts/bench-inference.ts (TypeScript) on Node 20 through Vite's module runner, like bench-runtime.mjs.
// Usage: node scripts/bench-inference.mjs [node|chromium|both]   (prints the figures; Chromium needs Debian's chromium)
// The run happens while the entry module is imported: runnerImport closes its runner once the import returns, and
// loading onnxruntime-web in Node is a dynamic import that needs it open.
import { runnerImport } from 'vite';

await runnerImport(new URL('./bench-inference-run.ts', import.meta.url).pathname, {
  configFile: false,
  logLevel: 'error',
});
