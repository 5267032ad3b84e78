// A sidecar larger than SIDECAR_MAX_BYTES (1 MiB, docs/contract.md) is refused with MODEL_LOAD_FAILED before it is
// parsed, however it comes: fetched by URL, given as text, or read by the CLI. Each oversized sidecar here is a real,
// valid sidecar padded with trailing spaces, so only its size can refuse it.
import { mkdtempSync, readdirSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterEach, describe, expect, it, vi } from 'vitest';
import { runCli } from '../../../src/cli/runCli.ts';
import { isSpeechFaceError } from '../../../src/errors.ts';
import { loadModel } from '../../../src/inference/loadModel.ts';
import { SIDECAR_MAX_BYTES } from '../../../src/inference/sidecar.ts';
import { captureIo } from '../cli/captureIo.ts';

const root = new URL('../../../', import.meta.url).pathname;
const SIDECAR_TEXT = readFileSync(join(root, 'tests/fixtures/models/tiny-direct.json'), 'utf8');
/** The sidecar, one byte over the cap. */
const OVERSIZED = SIDECAR_TEXT + ' '.repeat(SIDECAR_MAX_BYTES + 1 - Buffer.byteLength(SIDECAR_TEXT));
const SIZE_PROBLEM = `is ${SIDECAR_MAX_BYTES + 1} bytes, over the ${SIDECAR_MAX_BYTES} bytes (1 MiB) a sidecar may have`;

afterEach(() => {
  vi.restoreAllMocks();
});

/** The sidecar-sized texts given to the JSON.parse spy `parse` (not the small ones that fetch's stand-ins parse). */
function parsedTexts(parse: { mock: { calls: unknown[][] } }): unknown[] {
  return parse.mock.calls.map(([text]) => text).filter((text) => typeof text === 'string' && text.length > 1000);
}

/** The error `promise` rejects with; fails if it resolves. */
function rejection(promise: Promise<unknown>): Promise<unknown> {
  return promise.then(
    () => {
      throw new Error('resolved; expected an error');
    },
    (error: unknown) => error,
  );
}

describe('the sidecar size cap', () => {
  it('is 1 MiB, the Python validator’s SIDECAR_MAX_BYTES, far above the shipped sidecars', () => {
    const python = readFileSync(join(root, 'training/speechface_training/sidecar.py'), 'utf8');
    const cap = /^SIDECAR_MAX_BYTES = ([\d_]+)$/m.exec(python)?.[1];
    expect(Number(cap?.replaceAll('_', ''))).toBe(SIDECAR_MAX_BYTES);
    expect(SIDECAR_MAX_BYTES).toBe(1024 * 1024);
    const shipped = readdirSync(join(root, 'public/models')).filter((name) => name.endsWith('.json'));
    expect(shipped).toEqual(expect.arrayContaining(['default.json', 'paper.json']));
    for (const name of shipped)
      expect(readFileSync(join(root, `public/models/${name}`)).byteLength, name).toBeLessThan(SIDECAR_MAX_BYTES / 10);
  });

  it('refuses a fetched sidecar one byte over it with MODEL_LOAD_FAILED naming the URL, without parsing it', async () => {
    const parse = vi.spyOn(JSON, 'parse');
    const fetch = vi.fn(async () => new Response(OVERSIZED));
    const url = 'https://models.example/huge.json';
    const error = await rejection(loadModel(url, { fetch, timeoutSeconds: Infinity }));
    expect(isSpeechFaceError(error, 'MODEL_LOAD_FAILED')).toBe(true);
    expect(String(error)).toContain(`the sidecar ${url} ${SIZE_PROBLEM}`);
    expect(fetch).toHaveBeenCalledTimes(1); // the ONNX file is not fetched
    expect(parsedTexts(parse)).toEqual([]);
  });

  it('refuses a sidecar given as text one byte over it with MODEL_LOAD_FAILED, without parsing it', async () => {
    const parse = vi.spyOn(JSON, 'parse');
    const source = { sidecar: OVERSIZED, onnx: new Uint8Array([1]), label: 'huge' };
    const error = await rejection(loadModel(source, { timeoutSeconds: Infinity }));
    expect(isSpeechFaceError(error, 'MODEL_LOAD_FAILED')).toBe(true);
    expect(String(error)).toContain(`huge's sidecar ${SIZE_PROBLEM}`);
    expect(parsedTexts(parse)).toEqual([]);
  });

  it('counts the UTF-8 bytes of a sidecar given as text, not its characters', async () => {
    // Under the cap in UTF-16 units, over it in UTF-8: "é" is one unit and two bytes.
    const padding = Math.ceil((SIDECAR_MAX_BYTES + 1 - Buffer.byteLength(SIDECAR_TEXT)) / 2);
    const text = SIDECAR_TEXT.replace('"name": "', `"name": "${'é'.repeat(padding)}`);
    expect(text.length).toBeLessThan(SIDECAR_MAX_BYTES);
    const error = await rejection(
      loadModel({ sidecar: text, onnx: new Uint8Array([1]) }, { timeoutSeconds: Infinity }),
    );
    expect(isSpeechFaceError(error, 'MODEL_LOAD_FAILED')).toBe(true);
    expect(String(error)).toContain('over the 1048576 bytes (1 MiB) a sidecar may have');
  });

  it('makes the CLI exit 1 with MODEL_LOAD_FAILED for a sidecar file one byte over it', async () => {
    const folder = mkdtempSync(join(tmpdir(), 'speechface-sidecar-size-'));
    const sidecarPath = join(folder, 'huge.json');
    writeFileSync(sidecarPath, OVERSIZED);
    const io = captureIo(sidecarPath);
    const wav = join(root, 'tests/fixtures/audio/grid-s1-bbaf3s.wav');
    expect(await runCli(['analyze', wav, '--model', sidecarPath], io)).toBe(1);
    expect(io.err).toContain(`MODEL_LOAD_FAILED: the sidecar ${sidecarPath} ${SIZE_PROBLEM}`);
  });
});
