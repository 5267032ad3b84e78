// `npm run bench`: runs scripts/bench-peers.ts (TypeScript) on Node 20 through Vite's module runner, like
// bench-features.mjs. Usage: node scripts/bench-peers.mjs [--quick]   (prints the table, writes bench/results.json;
// needs Debian's chromium, training/.venv and the corpora in /work/shared/data; about 8 minutes, --quick about 2)
import { runnerImport } from 'vite';

const { module } = await runnerImport(new URL('./bench-peers.ts', import.meta.url).pathname, {
  configFile: false,
  logLevel: 'error',
});
process.exitCode = await module.main(process.argv.slice(2));
