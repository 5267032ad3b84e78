// Readers of the fixtures the Python package writes: the sidecars of the fixture models (their `features` is
// FeatureConfig.to_dict()) and the golden vectors in tests/fixtures/golden/.
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';

const FIXTURES = fileURLToPath(new URL('../../fixtures/', import.meta.url));

/** The `features` object of the fixture model's sidecar for `preset` ("paper" or "default"), as JSON. */
export function readSidecarFeatures(preset: 'paper' | 'default'): unknown {
  const sidecar = JSON.parse(readFileSync(`${FIXTURES}models/random-${preset}.json`, 'utf8')) as { features: unknown };
  return sidecar.features;
}

export function fixturePath(relative: string): string {
  return `${FIXTURES}${relative}`;
}
