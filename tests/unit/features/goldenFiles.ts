// Readers of the fixtures the Python package writes: the sidecars of the fixture models (their `features` is
// FeatureConfig.to_dict()) and the golden vectors in tests/fixtures/golden/.
import { existsSync, readdirSync, readFileSync } from 'node:fs';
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

/** A float32 array as the golden files store it: base64 of little-endian bytes, row-major. */
interface EncodedArray {
  dtype: 'float32';
  shape: number[];
  data: string;
}

/** One `features-<preset>-<signal>.json` (format in tests/fixtures/golden/README.md), arrays decoded. */
export interface FeatureGolden {
  file: string;
  preset: string;
  signal: string;
  features: unknown;
  featureNames: string[];
  featureDimension: number;
  frameCount: number;
  samples: Float32Array;
  /** [frames, featureDimension] row-major, as are the two below. */
  raw: Float32Array;
  causalNormalized: Float32Array;
  globalNormalized: Float32Array;
  normalization: { mean: number[]; std: number[] };
  tolerance: { relative: number; absolute: number };
}

function decodeArray(encoded: EncodedArray, where: string): Float32Array {
  if (encoded.dtype !== 'float32') throw new Error(`${where}: dtype ${encoded.dtype}, expected float32`);
  const bytes = Buffer.from(encoded.data, 'base64');
  const array = new Float32Array(bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength));
  const expected = encoded.shape.reduce((product, size) => product * size, 1);
  if (array.length !== expected) throw new Error(`${where}: ${array.length} values for shape ${encoded.shape}`);
  return array;
}

/** Every feature golden file, sorted by name; an empty list means the fixtures are missing (a failure). */
export function readFeatureGoldens(): FeatureGolden[] {
  const folder = `${FIXTURES}golden/`;
  if (!existsSync(folder)) return [];
  return readdirSync(folder)
    .filter((name) => name.startsWith('features-') && name.endsWith('.json'))
    .sort()
    .map((file) => {
      const json = JSON.parse(readFileSync(folder + file, 'utf8')) as Record<string, unknown> & {
        samples: EncodedArray;
        raw: EncodedArray;
        causalNormalized: EncodedArray;
        globalNormalized: EncodedArray;
      };
      if (json['format'] !== 'speechface-golden-features' || json['formatVersion'] !== 1) {
        throw new Error(`${file}: not a speechface-golden-features v1 file; regenerate the goldens`);
      }
      return {
        ...(json as unknown as FeatureGolden),
        file,
        samples: decodeArray(json.samples, `${file} samples`),
        raw: decodeArray(json.raw, `${file} raw`),
        causalNormalized: decodeArray(json.causalNormalized, `${file} causalNormalized`),
        globalNormalized: decodeArray(json.globalNormalized, `${file} globalNormalized`),
      };
    });
}

/** A 16-bit PCM mono WAV fixture as float samples (value / 32768, as the Python side reads it) and its rate. */
export function readWavFixture(relative: string): { samples: Float32Array; sampleRateHz: number } {
  const bytes = readFileSync(`${FIXTURES}${relative}`);
  let sampleRateHz = 0;
  for (let offset = 12; offset + 8 <= bytes.length;) {
    const id = bytes.toString('ascii', offset, offset + 4);
    const size = bytes.readUInt32LE(offset + 4);
    if (id === 'fmt ') {
      if (
        bytes.readUInt16LE(offset + 8) !== 1 ||
        bytes.readUInt16LE(offset + 10) !== 1 ||
        bytes.readUInt16LE(offset + 22) !== 16
      ) {
        throw new Error(`${relative}: expected mono 16-bit PCM`);
      }
      sampleRateHz = bytes.readUInt32LE(offset + 12);
    }
    if (id === 'data') {
      const samples = Float32Array.from({ length: size / 2 }, (_, i) => bytes.readInt16LE(offset + 8 + 2 * i) / 32768);
      return { samples, sampleRateHz };
    }
    offset += 8 + size + (size % 2);
  }
  throw new Error(`${relative}: no data chunk`);
}

/** The `features` object of `preset`'s speech golden: the preset as the Python package defines it now. */
export function readGoldenFeatures(preset: 'paper' | 'default'): unknown {
  const path = `${FIXTURES}golden/features-${preset}-speech.json`;
  return (JSON.parse(readFileSync(path, 'utf8')) as { features: unknown }).features;
}
