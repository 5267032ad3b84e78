// Before/after of a change to the live path, in one invocation: the same live mode (scripts/bench-thread-cost.ts) of
// this tree and of a baseline tree (another commit's files, e.g. `git archive <commit> src tests public package.json
// tsconfig.json | tar -x -C DIR` with `node_modules` linked to this one's), each served by its own dev server, the two
// interleaved over `rounds` (the order alternating), so that a change of load hits both. Figures only;
// `node scripts/bench-runtime.mjs --compare DIR [rounds] [--worklet]` prints them (docs/benchmarks.md).
import os from 'node:os';
import { speechBetweenSilences } from '../tests/e2e/demoFixtures.ts';
import { startRuntimeServer } from '../tests/e2e/runtime-server.ts';
import { measureMode, type ThreadCostRun } from './bench-thread-cost.ts';

export interface ComparedRun extends ThreadCostRun {
  tree: 'baseline' | 'this';
}

/** Runs `mode` of both trees `rounds` times each, interleaved (baseline first in odd rounds). */
export async function compareLive(
  baselineRoot: string,
  options: { rounds?: number; measureSeconds?: number; mode?: 'worker-track' | 'worker-worklet' } = {},
): Promise<ComparedRun[]> {
  const { rounds = 3, measureSeconds = 20, mode = 'worker-track' } = options;
  const wav = speechBetweenSilences(1.5);
  const baseline = await startRuntimeServer(baselineRoot);
  const current = await startRuntimeServer();
  const runs: ComparedRun[] = [];
  try {
    for (let round = 1; round <= rounds; round += 1) {
      const order = round % 2 === 1 ? (['baseline', 'this'] as const) : (['this', 'baseline'] as const);
      for (const tree of order) {
        const url = tree === 'baseline' ? baseline.url : current.url;
        runs.push({ ...(await measureMode(mode, url, wav.path, 4, measureSeconds, round)), tree });
      }
    }
  } finally {
    await baseline.server.close();
    await current.server.close();
  }
  return runs;
}

/** The runs as lines of text, then each tree's mean Worker and renderer-main CPU. */
export function formatComparison(runs: readonly ComparedRun[]): string[] {
  const lines = [`live path before/after (${os.cpus().length} cores; % of one core by /proc):`];
  const worker = (run: ComparedRun): number => run.threads['renderer/DedicatedWorker'] ?? 0;
  const main = (run: ComparedRun): number => run.threads['renderer/chromium'] ?? 0;
  for (const run of runs)
    lines.push(
      `  round ${run.round} ${run.tree.padEnd(8)} ${run.mode} (load ${run.loadAverage.toFixed(2)}): the Worker ` +
        `${worker(run).toFixed(2)} %, the renderer's main thread ${main(run).toFixed(2)} %, all threads ` +
        `${run.totalCpuPercent.toFixed(1)} %, ${run.framesPerSecond.toFixed(1)} frames/s; the Worker woke ` +
        `${(run.wakesPerSecond['renderer/DedicatedWorker'] ?? 0).toFixed(1)} times a second`,
    );
  for (const tree of ['baseline', 'this'] as const) {
    const own = runs.filter((run) => run.tree === tree);
    const mean = (f: (run: ComparedRun) => number): string =>
      (own.reduce((sum, run) => sum + f(run), 0) / own.length).toFixed(2);
    const wakes = (run: ComparedRun): number => run.wakesPerSecond['renderer/DedicatedWorker'] ?? 0;
    lines.push(
      `  ${tree}: the Worker ${mean(worker)} % (${mean(wakes)} wakes/s), main ${mean(main)} % (mean of ${own.length})`,
    );
  }
  return lines;
}
