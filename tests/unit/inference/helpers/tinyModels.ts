// Tiny random-weight ONNX models + sidecars exported by the venv's torch (helpers/export_tiny_model.py), with the
// outputs Python onnxruntime gives on fixed inputs. Exported once into a temporary folder named by the script's hash.
import { execFileSync } from 'node:child_process';
import { createHash } from 'node:crypto';
import { existsSync, mkdirSync, readFileSync, renameSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';

const PYTHON = new URL('../../../../training/.venv/bin/python', import.meta.url).pathname;
const SCRIPT = new URL('./export_tiny_model.py', import.meta.url).pathname;

let folder: string | undefined;

export interface TinyModel {
  sidecar: Record<string, unknown>;
  onnx: Uint8Array;
  /** Fixed inputs `[batch, 6, 4]` and Python onnxruntime's outputs for them `[batch, outputs]`. */
  io: { inputs: number[]; outputs: number[]; batch: number };
}

export function tinyModel(name: 'tiny-direct' | 'tiny-pattern'): TinyModel {
  if (!folder) {
    const hash = createHash('sha256').update(readFileSync(SCRIPT)).digest('hex').slice(0, 12);
    folder = join(tmpdir(), `speechface-tiny-${hash}`);
    if (!existsSync(folder)) {
      if (!existsSync(PYTHON)) throw new Error(`no Python venv at ${PYTHON}: run bash scripts/setup-python.sh`);
      const partial = `${folder}.${process.pid}`;
      mkdirSync(partial, { recursive: true });
      execFileSync(PYTHON, ['-W', 'ignore', SCRIPT, partial], { stdio: 'pipe' });
      try {
        renameSync(partial, folder);
      } catch (error) {
        if (!existsSync(folder)) throw error; // another test file exported it first
      }
    }
  }
  return {
    sidecar: JSON.parse(readFileSync(join(folder, `${name}.json`), 'utf8')) as Record<string, unknown>,
    onnx: new Uint8Array(readFileSync(join(folder, `${name}.onnx`))),
    io: JSON.parse(readFileSync(join(folder, `${name}-io.json`), 'utf8')) as TinyModel['io'],
  };
}
