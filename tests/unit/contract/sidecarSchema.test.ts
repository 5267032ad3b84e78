import { readdirSync, readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { isSpeechFaceError } from '../../../src/errors.ts';
import { modelFeatureConfig } from '../../../src/inference/modelFeatures.ts';
import { parseSidecar } from '../../../src/inference/sidecar.ts';
import { parseSmoothing } from '../../../src/inference/smoothing.ts';
import { conforms } from './jsonSchema.ts';

// The sidecar contract is written once, as training/speechface_training/sidecar.schema.json. The runtime keeps its
// hand validation (no schema library in the bundle); this proves it accepts exactly what the schema accepts, on
// the shipped models, every fixture sidecar and the mutated sidecars of tests/fixtures/contract/ (which the Python
// suite checks the same way, training/tests/test_sidecar_schema.py).

const ROOT = new URL('../../../', import.meta.url);
const readJson = (path: string): unknown => JSON.parse(readFileSync(new URL(path, ROOT), 'utf8'));
const SCHEMA = readJson('training/speechface_training/sidecar.schema.json') as Record<string, unknown>;

interface Mutation {
  name: string;
  base: string;
  set?: Record<string, unknown>;
  delete?: string[];
  schema: 'accept' | 'reject';
  crossField?: boolean;
}
const MUTATIONS = (readJson('tests/fixtures/contract/sidecar-mutations.json') as { mutations: Mutation[] }).mutations;

const sidecarFiles = ['public/models/', 'tests/fixtures/models/'].flatMap((folder) =>
  readdirSync(new URL(folder, ROOT))
    .filter((file) => file.endsWith('.json'))
    .map((file) => `${folder}${file}`)
    .filter((path) => (readJson(path) as { format?: unknown }).format === 'speechface-model'),
);

/** What loadModel checks before it opens a session (without the skipFeatureCheck test seam). */
function runtimeAccepts(json: unknown): boolean {
  try {
    const sidecar = parseSidecar(json, 'case');
    modelFeatureConfig(sidecar, 'case');
    parseSmoothing(sidecar.smoothing);
    return true;
  } catch (error) {
    if (!isSpeechFaceError(error, 'MODEL_INCOMPATIBLE')) throw error; // any other failure is a bug in the parser
    expect(error.message).toMatch(/Fix: /);
    return false;
  }
}

function expand(value: unknown): unknown {
  if (typeof value === 'object' && value !== null && '$repeat' in value && 'count' in value) {
    const { $repeat: item, count } = value as { $repeat: unknown; count: number };
    return Array.from({ length: count }, () => structuredClone(item));
  }
  if (typeof value === 'object' && value !== null && '$names' in value && 'count' in value) {
    const { $names: prefix, count } = value as { $names: string; count: number };
    return Array.from({ length: count }, (_, i) => `${prefix}${i + 1}`);
  }
  return value;
}

function parentOf(document: unknown, path: string): [Record<string, unknown> | unknown[], string | number] {
  const parts = path.split('.');
  const last = parts.pop()!;
  let node = document as Record<string, unknown> | unknown[];
  for (const part of parts) node = (Array.isArray(node) ? node[Number(part)] : node[part]) as typeof node;
  return [node, Array.isArray(node) ? Number(last) : last];
}

function mutated(mutation: Mutation): unknown {
  const sidecar = readJson(`tests/fixtures/models/${mutation.base}.json`);
  for (const [path, value] of Object.entries(mutation.set ?? {})) {
    const [parent, key] = parentOf(sidecar, path);
    (parent as Record<string | number, unknown>)[key] = expand(value);
  }
  for (const path of mutation.delete ?? []) {
    const [parent, key] = parentOf(sidecar, path);
    if (Array.isArray(parent)) parent.splice(key as number, 1);
    else delete parent[key as string];
  }
  return sidecar;
}

describe('the sidecar schema and the runtime validation', () => {
  it('accept every shipped model and the exported fixture models', () => {
    const shipped = sidecarFiles.filter((path) => path.startsWith('public/models/'));
    expect(shipped).toEqual(expect.arrayContaining(['public/models/default.json', 'public/models/paper.json']));
    for (const path of shipped) {
      expect(conforms(readJson(path), SCHEMA), path).toBe(true);
      expect(runtimeAccepts(readJson(path)), path).toBe(true);
    }
    for (const path of ['tests/fixtures/models/random-default.json', 'tests/fixtures/models/random-paper.json'])
      expect(conforms(readJson(path), SCHEMA) && runtimeAccepts(readJson(path)), path).toBe(true);
  });

  it.each(sidecarFiles)('agree on %s', (path) => {
    expect(runtimeAccepts(readJson(path))).toBe(conforms(readJson(path), SCHEMA));
  });

  it.each(MUTATIONS.map((mutation) => [mutation.name, mutation] as const))(
    'agree on a sidecar with %s',
    (_, mutation) => {
      const sidecar = mutated(mutation);
      expect(conforms(sidecar, SCHEMA)).toBe(mutation.schema === 'accept');
      expect(runtimeAccepts(sidecar)).toBe(mutation.schema === 'accept' && !mutation.crossField);
    },
  );

  it('refuse enormous sizes by their limit, naming the field', () => {
    const base = readJson('tests/fixtures/models/random-default.json') as Record<string, unknown>;
    expect(() => parseSidecar({ ...base, featureDimension: 1e9 })).toThrow(
      /"featureDimension" is 1000000000; .* 1 to 512/,
    );
    const context = { pastFrames: 1e9, futureFrames: 4 };
    expect(() => parseSidecar({ ...base, context })).toThrow(/"context.pastFrames" is 1000000000/);
    const output = { ...(base['output'] as object), faps: new Array(100_000).fill(3) };
    expect(() => parseSidecar({ ...base, output })).toThrow(/"output.faps" has 100000 FAPs/);
  });

  it('are checked by a schema reader that refuses keywords it does not implement', () => {
    expect(() => conforms(1, { type: 'integer', patternProperties: {} })).toThrow(/not implemented/);
    expect(conforms(16000, { type: 'integer' })).toBe(true);
    expect(conforms(3, { not: { multipleOf: 2 } })).toBe(true);
    expect(conforms([1, 1], { uniqueItems: true })).toBe(false);
  });
});
