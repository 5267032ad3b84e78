// Benchmark of inference alone (issue 11's "≤ 0.1 ms per output frame"): the shipped live model (the live sources'
// default, called once per output frame) through
// onnxruntime-web's wasm backend, 1 thread, in Node and in headless Chromium (Debian's chromium, the page served by a
// Vite dev server over the repository, tests/e2e/runtime-server.ts), the batch model against the sequence model
// and the streaming model (docs/contract.md, "Sequence model", "Streaming model"). Prints a Markdown table; never fails on a figure.
// Run: `node scripts/bench-inference.mjs [node|chromium|both]` (default both; about a minute).
import os from 'node:os';
import { readFileSync } from 'node:fs';
import { launchChromium, REPOSITORY_ROOT } from '../tests/e2e/browser.ts';
import { startRuntimeServer } from '../tests/e2e/runtime-server.ts';
import { inferenceCost, type InferenceCostRow } from './inferenceCost.ts';

const MODEL_NAME = 'live';
const MODEL = `${REPOSITORY_ROOT}/public/models/${MODEL_NAME}`;

async function inNode(): Promise<InferenceCostRow[]> {
  const sidecar = JSON.parse(readFileSync(`${MODEL}.json`, 'utf8')) as Record<
    'sequence' | 'streaming',
    { modelFile: string }
  >;
  const file = (name: string): Buffer => readFileSync(`${REPOSITORY_ROOT}/public/models/${name}`);
  return inferenceCost({
    sidecar,
    onnx: readFileSync(`${MODEL}.onnx`),
    sequenceOnnx: file(sidecar.sequence.modelFile),
    streamingOnnx: file(sidecar.streaming.modelFile),
  });
}

async function inChromium(): Promise<InferenceCostRow[]> {
  const { server, url } = await startRuntimeServer();
  const chromium = await launchChromium();
  try {
    const page = await chromium.browser.newPage();
    await page.goto(`${url}tests/e2e/runtime-page.html`, { waitUntil: 'domcontentloaded', timeout: 120_000 });
    await page.waitForFunction(() => (window as { pageReady?: boolean }).pageReady === true, undefined, {
      timeout: 120_000,
    });
    // As text: this file runs through Vite's module runner, which would rewrite an import() inside a function.
    const script = `(async () => {
      const { inferenceCost } = await import('${url}scripts/inferenceCost.ts');
      return inferenceCost('${url}public/models/${MODEL_NAME}.json');
    })()`;
    return (await page.evaluate(script)) as InferenceCostRow[];
  } finally {
    await chromium.close();
    await server.close();
  }
}

export function formatInferenceTable(results: { where: string; rows: InferenceCostRow[] }[]): string {
  const lines = [
    '| where | model | output frames per call | ms per output frame: median | 10th percentile | calls |',
    '| --- | --- | --- | --- | --- | --- |',
  ];
  for (const { where, rows } of results)
    for (const row of rows)
      lines.push(
        `| ${where} | ${row.model} | ${row.framesPerCall} | ${row.msPerFrame.toFixed(4)} | ` +
          `${row.msPerFrameP10.toFixed(4)} | ${row.calls} |`,
      );
  return lines.join('\n');
}

export async function main(where = 'both'): Promise<void> {
  const results: { where: string; rows: InferenceCostRow[] }[] = [];
  if (where !== 'chromium') results.push({ where: `Node ${process.version}`, rows: await inNode() });
  if (where !== 'node') results.push({ where: 'Chromium (headless)', rows: await inChromium() });
  console.log(
    `inference, shipped ${MODEL_NAME} model, onnxruntime-web wasm, 1 thread: ${os.cpus().length} cores, ` +
      `load average ${os.loadavg()[0]!.toFixed(2)}`,
  );
  console.log(formatInferenceTable(results));
}
